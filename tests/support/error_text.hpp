#pragma once
/// The text a failed Result shows, or "" on success, so a test can assert the exact message
/// (and success) in one comparison: `EXPECT_EQ(errorText(validateX(s)), "port = 0 must ...")`.

#include <string>

#include "core/common/result.hpp"

namespace hg::test {

template <class T>
std::string errorText(const Result<T>& result) {
  return result ? std::string() : result.error().text();
}

}  // namespace hg::test
