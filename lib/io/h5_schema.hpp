// Named, typed table schemas: a table's row is a plain struct, and one visitor function lists
// its columns in file order with unit and doc, in the style of the config code's `fields(v, s)`:
//
//   struct TrialRow { std::int32_t trial = 0; std::array<double, 3> position{}; };
//   template <class V>
//   void fields(V& v, const TrialRow& r) {
//     v("trial", r.trial, "", "trial index");
//     v("position", r.position, "m", "body origin");
//   }
//   io::TableOf<TrialRow> t(out, "/trials");   // creates or opens the columns
//   t.append(row);                              // one row, every column by name
//
// A member's C++ type fixes its column's type and width (double f64, float f32, std::int32_t
// i32, std::int64_t i64, std::uint8_t u8; std::array<T, N> is width N), and the column list
// and the row writes come from the same visitor, so inserting a field cannot shift the others.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/h5_output.hpp"

namespace huauv::io {

template <class T>
struct ColumnType;  // no column type for other C++ types (bool, int8, unsigned int, ...)
template <>
struct ColumnType<double> { static constexpr DType type = DType::f64; static constexpr int width = 1; };
template <>
struct ColumnType<float> { static constexpr DType type = DType::f32; static constexpr int width = 1; };
template <>
struct ColumnType<std::int32_t> { static constexpr DType type = DType::i32; static constexpr int width = 1; };
template <>
struct ColumnType<std::int64_t> { static constexpr DType type = DType::i64; static constexpr int width = 1; };
template <>
struct ColumnType<std::uint8_t> { static constexpr DType type = DType::u8; static constexpr int width = 1; };
template <class T, std::size_t N>
struct ColumnType<std::array<T, N>> {
  static_assert(ColumnType<T>::width == 1, "a column is 1-D or 2-D");
  static_assert(N >= 1);
  static constexpr DType type = ColumnType<T>::type;
  static constexpr int width = static_cast<int>(N);
};

namespace schema_detail {

struct ColumnLister {
  std::vector<Column> cols;
  template <class T>
  void operator()(const char* name, const T&, const char* unit, const char* doc) {
    cols.push_back({name, ColumnType<T>::type, ColumnType<T>::width, unit, doc});
  }
};

// Puts the fields into the columns in visitor order, which is the order the columns were
// created in (both come from the same visitor).
struct RowPutter {
  Table& t;
  int col = 0;
  template <class T>
  void operator()(const char*, const T& v, const char*, const char*) {
    static_assert(ColumnType<T>::width >= 1);
    t.put(col++, v);
  }
};

}  // namespace schema_detail

// The column list of a row struct, in file order.
template <class Row>
std::vector<Column> columns_of() {
  schema_detail::ColumnLister l;
  const Row r{};
  fields(l, r);
  return l.cols;
}

// A table whose rows are `Row`s. The reference to the underlying Table stays valid as long as
// the H5Output (see H5Output::table()).
template <class Row>
class TableOf {
 public:
  TableOf(H5Output& out, const std::string& group_path) : t_(&out.table(group_path, columns_of<Row>())) {}
  void append(const Row& r) {
    schema_detail::RowPutter p{*t_};
    fields(p, r);
    t_->end_row();
  }
  std::int64_t rows() const { return t_->rows(); }
  void truncate(std::int64_t rows) { t_->truncate(rows); }
  Table& table() const { return *t_; }

 private:
  Table* t_;
};

}  // namespace huauv::io
