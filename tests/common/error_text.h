#pragma once
// The message of the dal::Error a call throws ("" if it throws none), for tests that check
// what an error names.
#include <functional>
#include <string>

#include "core/model/types.h"

namespace dal::testing {

inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace dal::testing
