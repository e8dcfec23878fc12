#pragma once
// What the tests of bad input share: calling something that must refuse its input, and checking
// the message a user would read. Only std::invalid_argument counts as a refusal (every entry
// point throws it for bad input); any other exception goes on to the test, which gtest reports.
#include <gtest/gtest.h>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace livecanvas::test {

inline constexpr const char* kNothingThrown = "(no std::invalid_argument thrown)";

// The message of the std::invalid_argument that f() throws, or kNothingThrown when it returns.
template <class F>
std::string invalid_argument_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return kNothingThrown;
}

// Success when f() throws std::invalid_argument with every one of `parts` in its message; the
// failure says what the message was instead (or that nothing was thrown).
// EXPECT_TRUE(refused_with([&] { load_texture(path); }, {path, "is a GIF file"}));
template <class F>
::testing::AssertionResult refused_with(F&& f, std::initializer_list<std::string_view> parts) {
  const std::string message = invalid_argument_message(std::forward<F>(f));
  for (const std::string_view part : parts) {
    if (message.find(part) == std::string::npos) {
      return ::testing::AssertionFailure() << "the message \"" << message << "\" does not contain \"" << part
                                           << "\"";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace livecanvas::test
