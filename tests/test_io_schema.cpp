// Tests of lib/io/h5_schema.hpp: the column list of a row struct and TableOf writes by name.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "io/h5_schema.hpp"

namespace fs = std::filesystem;
using namespace huauv::io;

namespace {

struct RowV1 {
  std::int32_t id = 0;
  double x = 0;
  std::array<float, 2> pair{};
  std::uint8_t flag = 0;
};
template <class V>
void fields(V& v, const RowV1& r) {
  v("id", r.id, "", "row id");
  v("x", r.x, "m", "a length");
  v("pair", r.pair, "s", "two times");
  v("flag", r.flag, "", "0/1");
}

// RowV1 with a column inserted in the middle, as a later schema change would.
struct RowV2 {
  std::int32_t id = 0;
  std::int64_t inserted = 0;
  double x = 0;
  std::array<float, 2> pair{};
  std::uint8_t flag = 0;
};
template <class V>
void fields(V& v, const RowV2& r) {
  v("id", r.id, "", "row id");
  v("inserted", r.inserted, "", "new column");
  v("x", r.x, "m", "a length");
  v("pair", r.pair, "s", "two times");
  v("flag", r.flag, "", "0/1");
}

std::string tmp(const std::string& name) {
  return (fs::temp_directory_path() / ("huauv_schema_" + std::to_string(::getpid()) + "_" + name)).string();
}

}  // namespace

TEST(Schema, ColumnsFollowTheMemberTypes) {
  const auto c = columns_of<RowV1>();
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].name, "id");
  EXPECT_EQ(c[0].type, DType::i32);
  EXPECT_EQ(c[0].width, 1);
  EXPECT_EQ(c[1].type, DType::f64);
  EXPECT_EQ(c[1].unit, "m");
  EXPECT_EQ(c[1].doc, "a length");
  EXPECT_EQ(c[2].type, DType::f32);
  EXPECT_EQ(c[2].width, 2);
  EXPECT_EQ(c[3].type, DType::u8);
}

// The same rows through both schemas: every column read back by name holds the same values,
// so inserting a column shifted nothing.
TEST(Schema, AnInsertedColumnShiftsNoOther) {
  const std::string p1 = tmp("v1.h5"), p2 = tmp("v2.h5");
  {
    H5Output o1 = H5Output::create(p1), o2 = H5Output::create(p2);
    TableOf<RowV1> t1(o1, "/t");
    TableOf<RowV2> t2(o2, "/t");
    for (int i = 0; i < 5; ++i) {
      t1.append({i, 0.5 * i, {1.0f * i, -2.0f * i}, static_cast<std::uint8_t>(i % 2)});
      t2.append({i, 1000 + i, 0.5 * i, {1.0f * i, -2.0f * i}, static_cast<std::uint8_t>(i % 2)});
    }
    EXPECT_EQ(t1.rows(), 5);
    o1.commit(true);
    o2.commit(true);
  }
  const H5Reader r1(p1), r2(p2);
  for (const char* col : {"/t/id", "/t/x", "/t/flag"}) EXPECT_EQ(r1.read_f64(col), r2.read_f64(col)) << col;
  EXPECT_EQ(r1.read_f64_2d("/t/pair").data, r2.read_f64_2d("/t/pair").data);
  EXPECT_EQ(r2.read_i64("/t/inserted"), (std::vector<std::int64_t>{1000, 1001, 1002, 1003, 1004}));
  EXPECT_EQ(r1.read_f64("/t/x"), (std::vector<double>{0, 0.5, 1.0, 1.5, 2.0}));
  EXPECT_EQ(r2.dtype("/t/pair"), DType::f32);
  EXPECT_EQ(r2.get_attr_string("/t/x", "unit"), "m");
  fs::remove(p1);
  fs::remove(p2);
}
