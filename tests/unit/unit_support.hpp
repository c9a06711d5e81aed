#pragma once
// Small helpers shared by the unit tests (no gmock needed).

#include <gtest/gtest.h>

#include <functional>
#include <string>

namespace cell::test {

/// Success if `text` contains `part`; the failure message shows both.
inline ::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

/// Runs `f`, expects an exception of type E and returns its what() ("" and a test failure
/// if nothing or something else was thrown).
template <class E>
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected another exception type, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected an exception, nothing was thrown";
  return "";
}

}  // namespace cell::test

#define EXPECT_CONTAINS(text, part) EXPECT_TRUE(::cell::test::Contains((text), (part)))
