"""What the peer benchmarks (peer_smallvcm.py, peer_pbrt.py) share for timing whole processes: the
same processors for both renderers, and the processor time of finished child processes."""
import os, resource


def pinning(threads):
    """(a preexec function that pins a child to the first `threads` processors or None, processors available)."""
    try:
        cpus = sorted(os.sched_getaffinity(0))
    except AttributeError:
        return None, None
    if threads >= len(cpus):
        return None, len(cpus)
    keep = set(cpus[:threads])
    return (lambda: os.sched_setaffinity(0, keep)), len(cpus)


def children_cpu():
    """User + system seconds of all finished child processes so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime
