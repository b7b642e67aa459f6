// IFC GlobalIds and BCF UUIDs against published and real values.
#include "plumbline/bcf/ifc_guid.hpp"

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

namespace plumbline {
namespace {

TEST(IfcGuid, PublishedVector) {
  // buildingSMART's example (IFC GlobalId documentation), quoted in issue 14.
  const Result<Uuid> uuid = ParseUuid("f70dd363-bfe3-495d-84a0-2c02dcb7d4d2");
  ASSERT_TRUE(uuid.ok());
  EXPECT_EQ(CompressGuid(*uuid), "3t3TDZl_D9NOIWB0BSjzJI");
  const Result<Uuid> back = ExpandGlobalId("3t3TDZl_D9NOIWB0BSjzJI");
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(UuidString(*back), "f70dd363-bfe3-495d-84a0-2c02dcb7d4d2");
  EXPECT_TRUE(ParseUuid("F70DD363-BFE3-495D-84A0-2C02DCB7D4D2").ok());
}

TEST(IfcGuid, EveryGlobalIdOfTheDuplexRoundTrips) {
  std::ifstream in(PLUMBLINE_SHARED_DIR "/data/ifc/duplex.ifc");
  ASSERT_TRUE(in) << "shared/data/ifc/duplex.ifc";
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const std::regex entity(R"(=IFC[A-Z0-9]+\('([0-9A-Za-z_$]{22})',#)");
  int count = 0, windows = 0;
  for (auto it = std::sregex_iterator(s.begin(), s.end(), entity); it != std::sregex_iterator();
       ++it) {
    const std::string id = (*it)[1];
    const Result<Uuid> uuid = ExpandGlobalId(id);
    ASSERT_TRUE(uuid.ok()) << id;
    EXPECT_EQ(CompressGuid(*uuid), id);
    ++count;
    windows += it->str().starts_with("=IFCWINDOW(");
  }
  EXPECT_GT(count, 1000);  // every rooted entity of the file
  EXPECT_EQ(windows, 24);  // shared/data/README.md
}

TEST(IfcGuid, RejectsWhatIsNotAnId) {
  EXPECT_FALSE(ExpandGlobalId("3t3TDZl_D9NOIWB0BSjzJ").ok());   // 21 characters
  EXPECT_FALSE(ExpandGlobalId("4t3TDZl_D9NOIWB0BSjzJI").ok());  // first character > 3
  EXPECT_FALSE(ExpandGlobalId("3t3TDZl-D9NOIWB0BSjzJI").ok());  // '-' is not in the alphabet
  EXPECT_FALSE(ParseUuid("f70dd363bfe3-495d-84a0-2c02dcb7d4d2x").ok());
  EXPECT_FALSE(ParseUuid("g70dd363-bfe3-495d-84a0-2c02dcb7d4d2").ok());
  const Result<Uuid> bad = ParseUuid("f70dd363-bfe3-495d-84a0-2c02dcb7d4");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("36 characters"), std::string::npos);
}

TEST(IfcGuid, NameUuidsAreStableDistinctAndWellFormed) {
  const Uuid a = NameUuid("site/IfcWindow_N1-01");
  EXPECT_EQ(a, NameUuid("site/IfcWindow_N1-01"));
  std::set<std::string> seen;
  for (int i = 0; i < 1000; ++i) {
    const Uuid u = NameUuid("window " + std::to_string(i));
    EXPECT_EQ(u.bytes[6] >> 4, 8);  // version 8
    EXPECT_EQ(u.bytes[8] >> 6, 2);  // variant 10
    seen.insert(UuidString(u));
    EXPECT_TRUE(ParseUuid(UuidString(u)).ok());
  }
  EXPECT_EQ(seen.size(), 1000u);
}

}  // namespace
}  // namespace plumbline
