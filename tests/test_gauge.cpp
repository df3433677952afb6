// The named gauges of the attitude theory (src/model/gauge.cpp).
#include <gtest/gtest.h>

#include "deprit/engine/homological.hpp"
#include "deprit/model/gauge.hpp"
#include "random_series.hpp"

namespace {
using namespace deprit;

TEST(Gauge, NamesRoundTrip) {
  EXPECT_EQ(parse_gauge("zero-mean"), Gauge::zero_mean);
  EXPECT_EQ(parse_gauge("paper"), Gauge::paper);
  for (Gauge g : {Gauge::zero_mean, Gauge::paper}) EXPECT_EQ(parse_gauge(to_string(g)), g);
  EXPECT_THROW(parse_gauge("average"), std::invalid_argument);
  EXPECT_THROW(parse_gauge("Paper"), std::invalid_argument);
  EXPECT_THROW(parse_gauge(""), std::invalid_argument);
}

TEST(Gauge, RulesOfTheFirstTransformation) {
  deprit::testing::RandomSeries random(21);
  const auto& s = random.symbols();
  const std::size_t mu = s->angle_index("mu");
  EXPECT_FALSE(attitude::first_transformation_gauge(Gauge::zero_mean, mu));  // φ_m = 0
  const GaugeRule paper = attitude::first_transformation_gauge(Gauge::paper, mu);
  ASSERT_TRUE(paper);
  for (int trial = 0; trial < 10; ++trial) {
    const Series W = random();
    for (int m : {1, 2, 4, 5, 12}) EXPECT_TRUE(paper(m, W).is_zero()) << "m = " << m;
    EXPECT_TRUE(paper(3, W) == even_harmonics_at_zero(W, mu));
  }
}

}  // namespace
