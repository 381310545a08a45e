// What the user sees when an exception reaches main: one "neumann: error: ..." line and exit code 1
// (like a failed write), never std::terminate's abort and core dump.
#pragma once
#include <cstdio>
#include <exception>
#include <new>
#include <string>

namespace neumann {

struct FatalError {
    std::string message;  // the whole line, without the newline
    int exit_code = 1;
};

/// Prints "neumann: error: msg" on stderr: the form of every command-line error.
inline void print_error(const std::string& msg) { std::fprintf(stderr, "neumann: error: %s\n", msg.c_str()); }

/// Describes the exception e (std::bad_alloc, any std::exception, or anything else thrown).
inline FatalError describe_exception(const std::exception_ptr& e) {
    try {
        std::rethrow_exception(e);
    } catch (const std::bad_alloc&) {
        return {"neumann: error: out of memory (try a smaller --resolution, --spp pass or scene)"};
    } catch (const std::exception& ex) {
        return {std::string("neumann: error: ") + ex.what()};
    } catch (...) {
        return {"neumann: error: unexpected internal failure (an exception of unknown type)"};
    }
}

}  // namespace neumann
