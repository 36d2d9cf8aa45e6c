#include "sweep_axes.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace rolldem {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_axis(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SweepAxes, ListKeepsTheValuesAsWritten) {
  const SweepAxis axis = parse_axis("rolling=none,A,B,C");
  EXPECT_EQ(axis.key, "rolling");
  EXPECT_EQ(axis.values, (std::vector<std::string>{"none", "A", "B", "C"}));
  EXPECT_EQ(parse_axis("k_s=1e6").values, (std::vector<std::string>{"1e6"}));
  EXPECT_EQ(parse_axis("mu_s=-0.5,1e+06").values, (std::vector<std::string>{"-0.5", "1e+06"}));
}

TEST(SweepAxes, RangeIncludesBothEndsWithoutRoundOffDigits) {
  EXPECT_EQ(parse_axis("mu_s=0.3:0.7:5").values,
            (std::vector<std::string>{"0.3", "0.4", "0.5", "0.6", "0.7"}));
  EXPECT_EQ(parse_axis("k_s=1e6:3e6:3").values, (std::vector<std::string>{"1e+06", "2e+06", "3e+06"}));
  EXPECT_EQ(parse_axis("x=1:-1:3").values, (std::vector<std::string>{"1", "0", "-1"}));
}

TEST(SweepAxes, ErrorsNameTheSetAndWhatIsAllowed) {
  EXPECT_NE(error_of("k_s").find("--set k_s: no '='"), std::string::npos);
  EXPECT_NE(error_of("K-S=1").find("key 'K-S' (allowed: a configuration key"), std::string::npos);
  EXPECT_NE(error_of("k_s=").find("value '' (allowed: letters, digits"), std::string::npos);
  EXPECT_NE(error_of("k_s=1,,2").find("value ''"), std::string::npos);
  EXPECT_NE(error_of("out=a/b").find("value 'a/b'"), std::string::npos);
  EXPECT_NE(error_of("k_s=1,2,1").find("value 1 is listed twice"), std::string::npos);
  EXPECT_NE(error_of("mu_s=0.3:0.7:1").find("count '1' (allowed: an integer from 2"), std::string::npos);
  EXPECT_NE(error_of("mu_s=0.3:0.7:2.5").find("count '2.5'"), std::string::npos);
  EXPECT_NE(error_of("mu_s=0.3:abc:5").find("'abc' is not a finite number"), std::string::npos);
  EXPECT_NE(error_of("mu_s=0.3:0.7").find("is not a range (allowed: start:stop:count)"), std::string::npos);
  EXPECT_NE(error_of("mu_s=0:inf:3").find("'inf' is not a finite number"), std::string::npos);
}

TEST(SweepAxes, ProductVariesTheFirstAxisSlowest) {
  const std::vector<SweepPoint> points = cartesian_product({parse_axis("a=1,2"), parse_axis("b=x,y,z")});
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0], (SweepPoint{{"a", "1"}, {"b", "x"}}));
  EXPECT_EQ(points[2], (SweepPoint{{"a", "1"}, {"b", "z"}}));
  EXPECT_EQ(points[3], (SweepPoint{{"a", "2"}, {"b", "x"}}));
  EXPECT_THROW(cartesian_product({parse_axis("a=1"), parse_axis("a=2")}), std::invalid_argument);
}

}  // namespace
}  // namespace rolldem
