// Runs f, expects it to throw apprentice::Error(kConfig), and returns the message ("" and a test
// failure otherwise), so a test can check what a config error names.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "core/common/error.h"

namespace apprentice::testing {

inline std::string ConfigErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kConfig) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "expected a config error";
  return "";
}

}  // namespace apprentice::testing
