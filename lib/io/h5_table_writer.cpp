// Table: buffered rows, conversion into the column types, block writes, truncate; and the
// creation of a new table's columns.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "io/h5_attributes.hpp"
#include "io/h5_file_state.hpp"

namespace huauv::io {

using namespace detail;

namespace {

// ---- value conversion (put) ----------------------------------------------------------------

template <class Dst, class Src>
bool convert(Src v, Dst& out) {
  if constexpr (std::is_floating_point_v<Dst>) {
    out = static_cast<Dst>(v);
    return true;
  } else if constexpr (std::is_floating_point_v<Src>) {
    if (!std::isfinite(v) || std::trunc(v) != v) return false;
    // lowest() is -2^k exactly; max()+1 is 2^k exactly.
    constexpr double lo = static_cast<double>(std::numeric_limits<Dst>::lowest());
    constexpr double hi = static_cast<double>(std::numeric_limits<Dst>::max()) + 1.0;
    if (static_cast<double>(v) < lo || static_cast<double>(v) >= hi) return false;
    out = static_cast<Dst>(v);
    return true;
  } else {
    if (!std::in_range<Dst>(v)) return false;
    out = static_cast<Dst>(v);
    return true;
  }
}

template <class Src>
std::string value_str(Src v) {
  if constexpr (std::is_floating_point_v<Src>) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", static_cast<double>(v));
    return b;
  } else {
    return std::to_string(v);
  }
}

}  // namespace

Table::Table(detail::FileState* f, std::string path, std::vector<Column> cols)
    : file_(f), path_(std::move(path)), cols_(std::move(cols)), st_(cols_.size()) {}

Table::~Table() { release(); }

void Table::release() noexcept {
  for (auto& s : st_) {
    if (s.ds >= 0) H5Dclose(s.ds);
    s.ds = -1;
    std::vector<unsigned char>().swap(s.buf);
    s.got = false;
  }
  got_ = 0;
  buffered_ = 0;
  open_ = false;
}

std::string Table::where() const { return (file_ ? file_->path : std::string("?")) + ":" + path_; }

void Table::check_open() const {
  if (!open_ || !file_ || !file_->open())
    throw IoError("table " + where() + ": file is closed");
  if (file_->broken)
    throw IoError("table " + where() + ": an earlier write to " + file_->path + " failed");
}

Table::ColState& Table::begin_put(int col, int n) {
  check_open();
  if (col < 0 || col >= static_cast<int>(st_.size()))
    throw IoError("table " + where() + ": column index " + std::to_string(col) + " out of range (" +
                  std::to_string(st_.size()) + " columns)");
  ColState& s = st_[col];
  if (n != s.width)
    throw IoError("table " + where() + ", column '" + cols_[col].name + "': got " +
                  std::to_string(n) + " values, width is " + std::to_string(s.width));
  if (s.got)
    throw IoError("table " + where() + ", column '" + cols_[col].name +
                  "': second value for row " + std::to_string(rows()) + " (missing end_row()?)");
  return s;
}

namespace {
// Converts and stores n values; returns the index of the first value that does not fit the
// column type exactly, or -1.
template <class Src>
int store(DType type, unsigned char* dst, const Src* v, int n) {
  auto put_all = [&]<class Dst>(Dst*) -> int {
    if constexpr (std::is_same_v<Dst, Src>) {
      std::memcpy(dst, v, sizeof(Dst) * n);
    } else {
      for (int i = 0; i < n; ++i) {
        Dst x;
        if (!convert<Dst>(v[i], x)) return i;
        std::memcpy(dst + i * sizeof(Dst), &x, sizeof(Dst));
      }
    }
    return -1;
  };
  switch (type) {
    case DType::f64: return put_all(static_cast<double*>(nullptr));
    case DType::f32: return put_all(static_cast<float*>(nullptr));
    case DType::i32: return put_all(static_cast<std::int32_t*>(nullptr));
    case DType::i64: return put_all(static_cast<std::int64_t*>(nullptr));
    case DType::u8: return put_all(static_cast<std::uint8_t*>(nullptr));
  }
  return -1;
}
}  // namespace

#define HUAUV_PUT_IMPL(col, ptr, n)                                                         \
  do {                                                                                      \
    ColState& s = begin_put(col, n);                                                        \
    const Column& c = cols_[col];                                                           \
    if (int bad = store(c.type, s.buf.data() + buffered_ * s.row_bytes, ptr, n); bad >= 0)  \
      throw IoError("table " + where() + ", column '" + c.name + "': value " +              \
                    value_str((ptr)[bad]) + " not representable as " + dtype_name(c.type)); \
    s.got = true;                                                                           \
    ++got_;                                                                                 \
  } while (0)

void Table::put(int col, double v) { HUAUV_PUT_IMPL(col, &v, 1); }
void Table::put(int col, std::int64_t v) { HUAUV_PUT_IMPL(col, &v, 1); }
void Table::put_u64(int col, std::uint64_t v) { HUAUV_PUT_IMPL(col, &v, 1); }
void Table::put(int col, const double* v, int n) { HUAUV_PUT_IMPL(col, v, n); }
void Table::put(int col, const float* v, int n) { HUAUV_PUT_IMPL(col, v, n); }
void Table::put(int col, const std::int32_t* v, int n) { HUAUV_PUT_IMPL(col, v, n); }
void Table::put(int col, const std::int64_t* v, int n) { HUAUV_PUT_IMPL(col, v, n); }
void Table::put(int col, const std::uint8_t* v, int n) { HUAUV_PUT_IMPL(col, v, n); }
#undef HUAUV_PUT_IMPL

void Table::end_row() {
  check_open();
  const int n = static_cast<int>(st_.size());
  if (got_ != n) {
    std::string missing;
    for (int i = 0; i < n; ++i)
      if (!st_[i].got) missing += (missing.empty() ? "" : ", ") + cols_[i].name;
    for (auto& s : st_) s.got = false;
    got_ = 0;
    throw IoError("table " + where() + ": row " + std::to_string(rows()) +
                  " incomplete, no value for column(s) " + missing + " (row discarded)");
  }
  for (auto& s : st_) s.got = false;
  got_ = 0;
  ++buffered_;
  // Write when the buffer is full or the file reaches a block boundary (keeps chunks aligned).
  if (buffered_ == block_rows_ || (persisted_ + buffered_) % block_rows_ == 0) {
    write_buffered();
    file_->h5flush();
  }
}

std::int64_t Table::rows() const { return persisted_ + buffered_; }
std::int64_t Table::persisted_rows() const { return persisted_; }

void Table::write_buffered() {
  if (buffered_ == 0) return;
  ErrGuard g;
  const std::int64_t total = persisted_ + buffered_;
  for (size_t i = 0; i < st_.size(); ++i) {
    ColState& s = st_[i];
    const bool two_d = cols_[i].width > 1;
    const int rank = two_d ? 2 : 1;
    hsize_t dims[2] = {static_cast<hsize_t>(total), static_cast<hsize_t>(s.width)};
    hsize_t start[2] = {static_cast<hsize_t>(persisted_), 0};
    hsize_t count[2] = {static_cast<hsize_t>(buffered_), static_cast<hsize_t>(s.width)};
    auto err = [&](const char* what) {
      file_->broken = true;
      fail(std::string("cannot ") + what + " " + file_->path + ":" + join(path_, cols_[i].name));
    };
    if (H5Dset_extent(s.ds, dims) < 0) err("extend");
    Space fsp(H5Dget_space(s.ds));
    if (!fsp.ok() ||
        H5Sselect_hyperslab(fsp.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0)
      err("select rows of");
    Space msp(H5Screate_simple(rank, count, nullptr));
    if (!msp.ok()) err("create memory space for");
    if (H5Dwrite(s.ds, s.mtype, msp.get(), fsp.get(), H5P_DEFAULT, s.buf.data()) < 0)
      err("write");
  }
  // A half-filled pending row (flush() between put() calls) moves to the buffer start.
  for (auto& s : st_)
    if (s.got)
      std::memmove(s.buf.data(), s.buf.data() + buffered_ * s.row_bytes,
                   static_cast<size_t>(s.row_bytes));
  persisted_ = total;
  buffered_ = 0;
  file_->check_io();
}

void Table::flush() {
  check_open();
  write_buffered();
  file_->h5flush();
}

void Table::truncate(std::int64_t n) {
  check_open();
  if (n < 0 || n > rows())
    throw IoError("table " + where() + ": cannot truncate to " + std::to_string(n) + " rows (has " +
                  std::to_string(rows()) + ")");
  for (auto& s : st_) s.got = false;
  got_ = 0;
  if (n >= persisted_) {
    buffered_ = n - persisted_;
    return;
  }
  buffered_ = 0;
  ErrGuard g;
  for (size_t i = 0; i < st_.size(); ++i) {
    hsize_t dims[2] = {static_cast<hsize_t>(n), static_cast<hsize_t>(st_[i].width)};
    if (H5Dset_extent(st_[i].ds, dims) < 0) {
      file_->broken = true;
      fail("cannot truncate " + file_->path + ":" + join(path_, cols_[i].name));
    }
  }
  persisted_ = n;
  file_->check_io();
  file_->h5flush();
}

int Table::col(const std::string& name) const {
  for (size_t i = 0; i < cols_.size(); ++i)
    if (cols_[i].name == name) return static_cast<int>(i);
  std::string all;
  for (const auto& c : cols_) all += (all.empty() ? "" : ", ") + c.name;
  throw IoError("table " + where() + " has no column '" + name + "' (columns: " + all + ")");
}


void detail::FileState::open_table(Table& t, bool* created) {
  ErrGuard g;
  const std::string where = path + ":" + t.path_;
  std::set<std::string> names;
  if (t.cols_.empty()) throw IoError("table " + where + ": no columns");
  std::int64_t table_row_bytes = 0;
  for (auto& c : t.cols_) {
    if (!valid_name(c.name)) throw IoError("table " + where + ": invalid column name '" + c.name + "'");
    if (!names.insert(c.name).second)
      throw IoError("table " + where + ": duplicate column '" + c.name + "'");
    if (c.width < 1) throw IoError("table " + where + ", column '" + c.name + "': width < 1");
    table_row_bytes += static_cast<std::int64_t>(c.width) * elem_size(c.type);
  }
  std::int64_t block = kMaxBlockRows;
  while (block > 1 && block * table_row_bytes > kMaxBlockBytes) block /= 2;
  t.block_rows_ = block;

  bool exists = path_exists(fid, t.path_);
  if (!exists) create_groups(fid, t.path_, path);
  Obj go = open_object(fid, path, t.path_, false);
  if (H5Iget_type(go.get()) != H5I_GROUP) throw IoError(where + " exists and is not a group");
  // Only datasets count as columns (a table group may also hold sub-groups).
  const std::vector<std::string> have = list_children(fid, path, t.path_, H5I_DATASET);
  *created = have.empty();

  if (*created)
    create_columns(t, go.get(), where, block);
  else
    open_existing_columns(t, go.get(), where, names, have, block);
  for (size_t i = 0; i < t.cols_.size(); ++i) {
    auto& s = t.st_[i];
    s.mtype = mem_type(t.cols_[i].type);
    s.esize = elem_size(t.cols_[i].type);
    s.width = t.cols_[i].width;
    s.row_bytes = static_cast<std::int64_t>(s.width) * s.esize;
    s.buf.assign(static_cast<size_t>(block * s.row_bytes), 0);
    s.got = false;
  }
  t.buffered_ = 0;
  t.got_ = 0;
  t.open_ = true;
}

void detail::FileState::create_columns(Table& t, hid_t group, const std::string& where, std::int64_t block) {
  for (size_t i = 0; i < t.cols_.size(); ++i) {
    const Column& c = t.cols_[i];
    auto& s = t.st_[i];
    const std::string dwhere = where + "/" + c.name;
    const int rank = c.width > 1 ? 2 : 1;
    const std::int64_t rb = static_cast<std::int64_t>(c.width) * elem_size(c.type);
    std::int64_t chunk = block;
    while (chunk > 1 && chunk * rb > kMaxChunkBytes) chunk /= 2;
    hsize_t dims[2] = {0, static_cast<hsize_t>(c.width)};
    hsize_t maxd[2] = {H5S_UNLIMITED, static_cast<hsize_t>(c.width)};
    hsize_t cdims[2] = {static_cast<hsize_t>(chunk), static_cast<hsize_t>(c.width)};
    Space sp(H5Screate_simple(rank, dims, maxd));
    Plist dcpl(H5Pcreate(H5P_DATASET_CREATE));
    if (!sp.ok() || !dcpl.ok() || H5Pset_chunk(dcpl.get(), rank, cdims) < 0 ||
        H5Pset_shuffle(dcpl.get()) < 0 || H5Pset_deflate(dcpl.get(), kDeflateLevel) < 0 ||
        H5Pset_fletcher32(dcpl.get()) < 0 || H5Pset_obj_track_times(dcpl.get(), false) < 0)
      fail("cannot set up column " + dwhere);
    Dset d(H5Dcreate2(group, c.name.c_str(), file_type(c.type), sp.get(), H5P_DEFAULT,
                      dcpl.get(), H5P_DEFAULT));
    if (!d.ok()) fail("cannot create column " + dwhere);
    write_attr_string(d.get(), "unit", c.unit, dwhere + " attribute 'unit'");
    write_attr_string(d.get(), "doc", c.doc, dwhere + " attribute 'doc'");
    s.ds = d.release();
  }
  t.persisted_ = 0;
}

}  // namespace huauv::io
