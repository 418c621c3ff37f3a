#include "aerorom/error.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <new>
#include <string>

#include "core/parallel.hpp"

using namespace aerorom;

namespace {

std::size_t count(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (auto p = s.find(part); p != std::string::npos; p = s.find(part, p + 1)) ++n;
  return n;
}

TEST(ErrorCollector, NothingRecordedThrowsNothing) {
  ErrorCollector c;
  EXPECT_TRUE(c.attempt([] {}));
  EXPECT_TRUE(c.empty());
  EXPECT_NO_THROW(c.throw_if_any());
}

TEST(ErrorCollector, OneProblemIsRethrownWithItsType) {
  ErrorCollector c;
  EXPECT_FALSE(c.attempt([] { throw InputError("a.csv", "column cl", "is not a number"); }));
  EXPECT_FALSE(c.attempt([] { throw InputError("a.csv", "column cl", "is not a number"); }));  // same message
  EXPECT_EQ(c.size(), 1u);
  try {
    c.throw_if_any();
    FAIL() << "nothing thrown";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "a.csv");
    EXPECT_EQ(e.where(), "column cl");
  }
}

TEST(ErrorCollector, SeveralProblemsBecomeOneListInOrder) {
  ErrorCollector c;
  c.attempt([] { throw InputError("m.json", "runs[0].file", "b.csv: file not found"); });
  c.attempt([] { throw NumericError("c.csv: the run never becomes periodic"); });
  c.attempt([] { throw ErrorList({"d.csv: one", "e.csv: two", "c.csv: the run never becomes periodic"}); });
  ASSERT_EQ(c.size(), 4u);  // the repeated message once
  try {
    c.throw_if_any();
    FAIL() << "nothing thrown";
  } catch (const ErrorList& e) {
    ASSERT_EQ(e.problems().size(), 4u);
    EXPECT_EQ(e.problems()[0], "m.json: runs[0].file: b.csv: file not found");
    EXPECT_EQ(e.problems()[3], "e.csv: two");
    const std::string w = e.what();
    EXPECT_EQ(w.rfind("4 problems:\n", 0), 0u) << w;
    EXPECT_NE(w.find("\n  d.csv: one\n"), std::string::npos) << w;
    EXPECT_EQ(w.back(), 'o') << "no trailing line break";
  }
}

TEST(ErrorCollector, InternalErrorsPassThrough) {
  ErrorCollector c;
  EXPECT_THROW(c.attempt([] { throw std::bad_alloc(); }), std::bad_alloc);
  EXPECT_TRUE(c.empty());
}

TEST(ErrorList, ListsTheFirstTwentyAndCountsAllUnderFourKiB) {
  std::vector<std::string> p;
  for (int i = 0; i < 26; ++i) p.push_back(fmt::format("run{:02d}.csv: bad", i));
  const std::string w = ErrorList(p).what();
  EXPECT_EQ(w.rfind("26 problems (the first 20 listed):\n", 0), 0u) << w;
  EXPECT_NE(w.find("run19.csv"), std::string::npos);
  EXPECT_EQ(w.find("run20.csv"), std::string::npos);
  EXPECT_NE(w.find("... and 6 more (26 problems in all)"), std::string::npos) << w;

  std::vector<std::string> longp(30, std::string(1500, 'x'));
  for (std::size_t i = 0; i < longp.size(); ++i) longp[i] += std::to_string(i);  // distinct
  const std::string lw = ErrorList(longp).what();
  EXPECT_LE(lw.size(), 4096u);
  EXPECT_NE(lw.find("(1501 bytes)"), std::string::npos);
  EXPECT_NE(lw.find("problems in all)"), std::string::npos);
  EXPECT_GE(count(lw, "\n  x"), 2u);
}

TEST(ParallelFor, GathersTheFailureOfEveryItem) {
  for (int threads : {1, 3}) {
    std::atomic<int> ran{0};
    try {
      detail::parallel_for(
          10, threads,
          [&](std::size_t i) {
            ++ran;
            if (i % 3 == 1) throw InputError(fmt::format("run{}.csv", i), "", "never periodic");
          },
          [](std::size_t, std::size_t) {});
      FAIL() << "nothing thrown";
    } catch (const ErrorList& e) {
      EXPECT_EQ(ran.load(), 10);
      ASSERT_EQ(e.problems().size(), 3u);
      EXPECT_EQ(e.problems()[0], "run1.csv: never periodic");  // index order, whatever the threads
      EXPECT_EQ(e.problems()[1], "run4.csv: never periodic");
      EXPECT_EQ(e.problems()[2], "run7.csv: never periodic");
    }
  }
}

TEST(ParallelFor, OneFailureKeepsItsTypeAndInternalErrorsWin) {
  EXPECT_THROW(detail::parallel_for(
                   4, 2,
                   [](std::size_t i) {
                     if (i == 2) throw NumericError("x");
                   },
                   [](std::size_t, std::size_t) {}),
               NumericError);
  EXPECT_THROW(detail::parallel_for(
                   4, 2,
                   [](std::size_t i) {
                     if (i == 0) throw NumericError("x");
                     if (i == 3) throw std::bad_alloc();
                   },
                   [](std::size_t, std::size_t) {}),
               std::bad_alloc);
}

}  // namespace
