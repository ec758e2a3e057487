// What a call throws, as tests of the input contract compare it: the message
// of the std::exception it threw, or "" when it threw none.
#pragma once

#include <exception>
#include <functional>
#include <string>

namespace hdr_stereo::test {

inline std::string errorOf(const std::function<void()>& call) {
  try {
    call();
  } catch (const std::exception& error) {
    return error.what();
  }
  return "";
}

}  // namespace hdr_stereo::test
