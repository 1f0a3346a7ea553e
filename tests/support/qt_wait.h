// Waiting for the GUI inside a GoogleTest body. QtTest's QTRY_* macros report a timeout to
// QtTest's own runner and `return` from the function, so under GoogleTest a wait that timed out
// passed silently; this one waits the same way (processing events) and fails the test.
#pragma once

#include <gtest/gtest.h>

#include <QTest>

#define RL_WAIT_FOR(expr, timeout_ms)                                                   \
  ASSERT_TRUE(QTest::qWaitFor([&]() { return static_cast<bool>(expr); }, (timeout_ms))) \
      << "waited " << (timeout_ms) << " ms for: " #expr
