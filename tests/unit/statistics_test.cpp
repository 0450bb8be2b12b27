// The one median of the tree (core/include/core/base/statistics.hpp).
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "core/base/statistics.hpp"

namespace tandem {
namespace {

TEST(Median, OddCountIsTheMiddleValue) {
  std::array<float, 5> v{9.0f, 1.0f, 5.0f, 3.0f, 7.0f};
  EXPECT_FLOAT_EQ(median(v), 5.0f);
}

TEST(Median, EvenCountIsTheMeanOfTheTwoMiddleValues) {
  std::vector<double> v{4.0, 1.0, 3.0, 10.0};
  EXPECT_DOUBLE_EQ(median(v), 3.5);
  std::array<float, 2> two{2.0f, 1.0f};
  EXPECT_FLOAT_EQ(median(two), 1.5f);
}

TEST(Median, RepeatedValuesAndOneValue) {
  std::vector<float> same{2.0f, 2.0f, 2.0f, 2.0f};
  EXPECT_FLOAT_EQ(median(same), 2.0f);
  std::array<double, 1> one{-4.0};
  EXPECT_DOUBLE_EQ(median(one), -4.0);
}

TEST(Median, NoValuesIsZero) {
  std::vector<float> none;
  EXPECT_FLOAT_EQ(median(none), 0.0f);
}

TEST(Median, ASpanOfPartOfABuffer) {
  std::array<float, 6> buffer{5.0f, 1.0f, 3.0f, 100.0f, 100.0f, 100.0f};
  EXPECT_FLOAT_EQ(median(std::span(buffer).first(3)), 3.0f);
}

}  // namespace
}  // namespace tandem
