#include "app/report/json_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/mini_json.hpp"

using robot::app::JsonWriter;

TEST(JsonWriter, WritesNestedDocumentsThatParseBack) {
  JsonWriter j;
  j.begin_object().value("a_m", 1.5).value("name", "x\"y\n").value("ok", true);
  j.begin_object("inner").value("n", std::uint64_t{7}).null("none").end_object();
  j.begin_array("list").value(nullptr, 1.0).value(nullptr, 2.0).end_array();
  j.end_object();
  const auto doc = robot::test::JsonParser::parse(j.str());
  EXPECT_DOUBLE_EQ(doc["a_m"].num, 1.5);
  EXPECT_EQ(doc["name"].str, "x\"y\n");
  EXPECT_TRUE(doc["ok"].b);
  EXPECT_EQ(doc.at("inner.n").num, 7);
  EXPECT_EQ(doc.at("inner.none").type, robot::test::Json::Type::Null);
  EXPECT_EQ(doc["list"].arr.size(), 2u);
}

TEST(JsonWriter, NumbersAreShortestRoundTripAndNonFiniteIsNull) {
  EXPECT_EQ(robot::app::format_number(0.1), "0.1");
  EXPECT_EQ(robot::app::format_number(-0.0), "0");
  EXPECT_EQ(robot::app::format_number(1e-300), "1e-300");
  EXPECT_EQ(robot::app::format_number(std::nan("")), "null");
  EXPECT_EQ(std::stod(robot::app::format_number(1.0 / 3.0)), 1.0 / 3.0);
}
