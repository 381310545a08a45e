// Whatever reaches main is reported as one "neumann: error: ..." line with a non-zero exit code.
#include <gtest/gtest.h>

#include <new>
#include <stdexcept>

#include "app/fatal_error.h"

using namespace neumann;

namespace {

template <class E>
FatalError described(E e) {
    try {
        throw e;
    } catch (...) {
        return describe_exception(std::current_exception());
    }
}

}  // namespace

TEST(FatalError, OutOfMemorySaysSo) {
    const FatalError f = described(std::bad_alloc());
    EXPECT_EQ(f.message.rfind("neumann: error: out of memory", 0), 0u) << f.message;
    EXPECT_NE(f.exit_code, 0);
}

TEST(FatalError, StandardExceptionGivesItsWhat) {
    const FatalError f = described(std::runtime_error("the disk caught fire"));
    EXPECT_EQ(f.message, "neumann: error: the disk caught fire");
    EXPECT_NE(f.exit_code, 0);
}

TEST(FatalError, AnythingElseStillGivesAnError) {
    const FatalError f = described(42);
    EXPECT_EQ(f.message.rfind("neumann: error: ", 0), 0u) << f.message;
    EXPECT_NE(f.exit_code, 0);
}
