// HDF5 output layer: buffered, chunked+compressed "tables" (groups of equal-length columns),
// atomic create (write to <path>.partial, rename on commit), append/resume with truncate,
// and a small reader. Layout convention: docs/hdf5_schema.md.
//
// Durability (docs/hdf5_schema.md, "Interrupted and killed runs"): the file is touched only
// by the automatic block writes (every block_rows() rows of a table) and by flush(),
// snapshot(), truncate() and commit(); each ends with H5Fflush. A process killed at any other
// moment leaves a file that opens and holds every row of the last such write. A kill *during*
// one (a few ms) may leave the file damaged: in create() mode only the .partial (the final
// path is never touched before commit()); in open_append() mode the file itself, which
// table() then detects and refuses. snapshot() makes a copy that is safe regardless.
//
// A full disk or an I/O error (docs/hdf5_schema.md, "A full disk and I/O errors") throws
// IoError naming the file and the system's reason; the file then takes no more writes, still
// closes cleanly, and a create() .partial is deleted.
//
// Single-threaded use only. No global state: HDF5's error printing is silenced per call, and
// the guarded file driver is registered per file.
#pragma once
#include <concepts>
#include <cstdint>
#include <map>
#include <memory>
#include <ranges>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace huauv::io {

// Every failure of this module. The message names the file and the HDF5 object.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What H5Reader throws: the file cannot be read as asked. It is damaged (a checksum fails, it
// is truncated), not HDF5, or lacks the object or type asked for. Bad input, not a failure of
// the run (the command line exits 2). The message names the file and the object.
class BadFileError : public IoError {
 public:
  using IoError::IoError;
};

enum class DType { f64, f32, i32, i64, u8 };
const char* dtype_name(DType t);  // "float64", "float32", "int32", "int64", "uint8"

// One column (= one HDF5 dataset of shape (N,) for width 1, (N, width) for width > 1).
// unit/doc are stored as string attributes "unit" and "doc" of the dataset.
struct Column {
  std::string name;
  DType type = DType::f64;
  int width = 1;
  std::string unit = "";
  std::string doc = "";
};

namespace detail {
struct FileState;
}

// A group of equal-length columns. Obtained from H5Output::table(); the reference stays valid
// until the H5Output is destroyed (after commit/close/abandon every call throws IoError).
//
// Writing a row: put() exactly one value (width 1) or one row of `width` values into every
// column, in any order, then end_row(). A row is part of the table only after end_row();
// flush()/commit() never write a half-filled row (it is dropped on commit/close).
class Table {
 public:
  Table(const Table&) = delete;
  Table& operator=(const Table&) = delete;
  ~Table();

  // Scalar into a width-1 column. Floating values into integer columns must be exactly
  // integral and in range; integers into any column must be representable (else IoError).
  void put(int col, double v);
  void put(int col, std::int64_t v);
  template <class T>
    requires std::is_arithmetic_v<T>
  void put(int col, T v) {
    if constexpr (std::is_floating_point_v<T>)
      put(col, static_cast<double>(v));
    else if constexpr (std::is_unsigned_v<T> && sizeof(T) >= sizeof(std::int64_t))
      put_u64(col, static_cast<std::uint64_t>(v));
    else
      put(col, static_cast<std::int64_t>(v));
  }
  // One row of n == width values (n is checked).
  void put(int col, const double* v, int n);
  void put(int col, const float* v, int n);
  void put(int col, const std::int32_t* v, int n);
  void put(int col, const std::int64_t* v, int n);
  void put(int col, const std::uint8_t* v, int n);
  // std::array / std::vector / std::span of one of the element types above.
  template <class R>
    requires std::ranges::contiguous_range<R> && std::ranges::sized_range<R>
  void put(int col, const R& r) {
    put(col, std::ranges::data(r), static_cast<int>(std::ranges::size(r)));
  }

  // Completes the row. Throws IoError naming the columns that got no value (the partial row is
  // discarded, so the table stays consistent and usable).
  void end_row();

  std::int64_t rows() const;           // persisted + buffered complete rows
  std::int64_t persisted_rows() const; // rows already written to the file
  void flush();                        // write buffered rows of this table + H5Fflush
  // Shrink every column to `rows` (<= rows()); drops buffered rows past it and any partial row.
  void truncate(std::int64_t rows);

  int col(const std::string& name) const;  // index by name; IoError if unknown
  const std::vector<Column>& columns() const { return cols_; }
  const std::string& path() const { return path_; }
  std::int64_t block_rows() const { return block_rows_; }

 private:
  friend class H5Output;
  friend struct detail::FileState;
  struct ColState;
  Table(detail::FileState* f, std::string path, std::vector<Column> cols);
  void check_open() const;
  std::string where() const;  // "<file>:<group>" for messages
  ColState& begin_put(int col, int n);
  void put_u64(int col, std::uint64_t v);
  void write_buffered();  // writes buffered rows, no H5Fflush
  void release() noexcept;

  detail::FileState* file_;
  std::string path_;
  std::vector<Column> cols_;
  std::vector<ColState> st_;
  std::int64_t persisted_ = 0;
  std::int64_t buffered_ = 0;
  std::int64_t block_rows_ = 4096;
  int got_ = 0;  // columns that received a value for the pending row
  bool open_ = false;
};

class H5Output {
 public:
  // New file: writes `final_path + ".partial"` (truncating a stale one), root attributes
  // complete = 0 and io_format_version. final_path is only replaced by commit().
  static H5Output create(const std::string& final_path);
  // Existing file (any file written by this module, complete or not) for appending in place.
  // Sets complete = 0 immediately (commit(true) sets it back).
  static H5Output open_append(const std::string& path);

  H5Output(H5Output&&) noexcept;
  H5Output& operator=(H5Output&&) noexcept;
  ~H5Output();  // without commit()/close(): abandon()

  // Creates the table (and intermediate groups), or opens the existing one; existing columns
  // must match exactly (names, types, widths; unit/doc are not compared). Calling it again
  // with the same path returns the same Table.
  Table& table(const std::string& group_path, const std::vector<Column>& cols);
  bool has_table(const std::string& group_path) const;

  // Attributes on "/" (root), a group (created if missing) or a column dataset. Replaces an
  // existing attribute of the same name. Strings are fixed-length UTF-8, so that no global
  // heap is needed (h5py reads numpy.bytes_; files before format 2 hold variable-length ones).
  void set_attr(const std::string& obj, const std::string& name, const std::string& v);
  void set_attr(const std::string& obj, const std::string& name, const char* v);
  void set_attr(const std::string& obj, const std::string& name, double v);
  void set_attr(const std::string& obj, const std::string& name, const std::vector<double>& v);
  template <std::integral T>
  void set_attr(const std::string& obj, const std::string& name, T v) {
    set_attr_int(obj, name, checked_i64(v));
  }
  void set_attr_int(const std::string& obj, const std::string& name, std::int64_t v);

  bool has_attr(const std::string& obj, const std::string& name) const;
  std::string get_attr_string(const std::string& obj, const std::string& name) const;
  std::int64_t get_attr_int(const std::string& obj, const std::string& name) const;
  double get_attr_double(const std::string& obj, const std::string& name) const;
  std::vector<double> get_attr_doubles(const std::string& obj, const std::string& name) const;

  void flush();                // every table's buffered rows, then H5Fflush
  // flush(), then copy the file as it is now to dest_path (via dest_path + ".partial" and
  // rename). The copy is a consistent file even if this process is later killed inside a
  // write, e.g. a copy of a training log next to each checkpoint.
  void snapshot(const std::string& dest_path);
  void commit(bool complete);  // flush, root attr complete, close; create(): rename onto final
  void abandon() noexcept;     // drop buffered rows, close; create(): delete the .partial
  void close();                // open_append() only: flush and close (complete stays 0)

  bool is_open() const;
  const std::string& path() const;          // file being written (.partial in create mode)
  const std::string& final_path() const;    // where commit() puts it

 private:
  H5Output() = default;
  template <std::integral T>
  static std::int64_t checked_i64(T v) {
    if constexpr (std::is_unsigned_v<T> && sizeof(T) >= sizeof(std::int64_t))
      if (v > static_cast<std::uint64_t>(INT64_MAX)) throw IoError("attribute value exceeds int64");
    return static_cast<std::int64_t>(v);
  }
  std::unique_ptr<detail::FileState> f_;
};

// Row-major 2-D column read back.
template <class T>
struct Matrix {
  std::vector<T> data;
  std::int64_t rows = 0;
  int width = 1;
  const T& operator()(std::int64_t r, int c) const { return data[r * width + c]; }
};

// Read-only access to a file written by this module (or any HDF5 file with numeric datasets).
// Every failure is a BadFileError naming the file and the object. Files of format 3 carry
// checksums on all their metadata, chunk indexes included, and on every chunk (Fletcher32), so a
// damaged byte fails the read instead of returning wrong numbers (format 2: all but the chunk
// indexes); older files are read as they are.
class H5Reader {
 public:
  explicit H5Reader(const std::string& path);
  H5Reader(H5Reader&&) noexcept;
  H5Reader& operator=(H5Reader&&) noexcept;
  ~H5Reader();

  bool exists(const std::string& path) const;               // any object
  std::vector<std::string> groups(const std::string& group = "/") const;    // child groups
  std::vector<std::string> datasets(const std::string& group) const;        // child datasets
  std::vector<std::string> tables() const;  // absolute paths of all groups holding datasets

  std::int64_t rows(const std::string& dataset) const;
  int width(const std::string& dataset) const;  // 1 for 1-D
  DType dtype(const std::string& dataset) const;
  // 1-D columns (throw for 2-D); values converted by HDF5 (exact for f32/f64 -> f64).
  std::vector<double> read_f64(const std::string& dataset) const;
  std::vector<std::int64_t> read_i64(const std::string& dataset) const;
  // 1-D or 2-D columns.
  Matrix<double> read_f64_2d(const std::string& dataset) const;
  Matrix<std::int64_t> read_i64_2d(const std::string& dataset) const;

  std::vector<std::string> attr_names(const std::string& obj) const;
  bool has_attr(const std::string& obj, const std::string& name) const;
  std::string get_attr_string(const std::string& obj, const std::string& name) const;
  std::int64_t get_attr_int(const std::string& obj, const std::string& name) const;
  double get_attr_double(const std::string& obj, const std::string& name) const;
  std::vector<double> get_attr_doubles(const std::string& obj, const std::string& name) const;

  const std::string& path() const { return path_; }

 private:
  template <class T>
  Matrix<T> read_matrix(const std::string& dataset, bool require_1d) const;
  void close() noexcept;
  std::string path_;
  std::int64_t fid_ = -1;     // hid_t
  std::int64_t driver_ = -1;  // hid_t of the file driver (h5_guarded_driver.hpp)
};

}  // namespace huauv::io
