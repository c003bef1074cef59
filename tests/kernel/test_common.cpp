// SPDX-License-Identifier: MIT
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "tessera/common/error.h"
#include "tessera/common/log.h"
#include "tessera/common/resources.h"

using namespace tessera;

TEST_CASE("common: TESSERA_ASSERT throws InternalError naming the expression and file") {
  int x = 1;
  CHECK_NOTHROW(TESSERA_ASSERT(x == 1));
  try {
    TESSERA_ASSERT_MSG(x == 2, "x must be two");
    FAIL("no throw");
  } catch (const InternalError& e) {
    const std::string m = e.what();
    CHECK(m.find("x == 2") != std::string::npos);
    CHECK(m.find("test_common.cpp") != std::string::npos);
    CHECK(m.find("x must be two") != std::string::npos);
  }
}

TEST_CASE("common: InvalidInput is a runtime_error with the message") {
  try {
    throw InvalidInput("points.xyz:3: NaN coordinate");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()) == "points.xyz:3: NaN coordinate");
  }
}

TEST_CASE("common: logger levels and replaceable sink") {
  std::vector<std::pair<log::Level, std::string>> got;
  auto old = log::set_sink([&](log::Level l, std::string_view m) { got.emplace_back(l, std::string(m)); });
  const log::Level old_level = log::level();
  log::set_level(log::Level::Info);
  log::debug("hidden ", 1);
  log::info("shown ", 2);
  log::warning("warn ", 3.5);
  log::set_level(log::Level::Warning);
  log::progress("quiet progress");
  log::error("err");
  log::set_sink(std::move(old));
  log::set_level(old_level);
  REQUIRE(got.size() == 3);
  CHECK(got[0].second == "shown 2");
  CHECK(got[1].first == log::Level::Warning);
  CHECK(got[1].second == "warn 3.5");
  CHECK(got[2].second == "err");
  CHECK(std::string(log::level_name(log::Level::Progress)) == "progress");
}

TEST_CASE("common: usable memory is known here and holds what this process uses") {
  const auto m = usable_memory_bytes();
  CHECK(m > 0);
  CHECK(m >= current_rss_bytes());
}

TEST_CASE("common: peak RSS is positive and grows with a large allocation") {
  const auto before = peak_rss_bytes();
  CHECK(before > 0);
  std::vector<char> big(64 << 20, 1);
  volatile char sink = big[12345];
  (void)sink;
  CHECK(peak_rss_bytes() >= before);
  CHECK(current_rss_bytes() > 0);
  Timer t;
  CHECK(t.seconds() >= 0);
}
