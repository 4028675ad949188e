// Opening an existing table for append: the columns must match the request, the last chunk of
// every column must still decode (a writer killed inside a flush can leave it damaged), and
// columns of unequal length (killed inside a block write) are cut to their common rows.
#include <algorithm>
#include <limits>

#include "io/h5_file_state.hpp"

namespace huauv::io {

using namespace detail;

void detail::FileState::open_existing_columns(Table& t, hid_t group, const std::string& where,
                                              const std::set<std::string>& names,
                                              const std::vector<std::string>& have, std::int64_t block) {
  // Existing table: the set of datasets must equal the requested columns.
  std::string extra, missing;
  for (auto& h : have)
    if (!names.count(h)) extra += (extra.empty() ? "" : ", ") + h;
  for (auto& c : t.cols_)
    if (std::find(have.begin(), have.end(), c.name) == have.end())
      missing += (missing.empty() ? "" : ", ") + c.name;
  if (!extra.empty() || !missing.empty())
    throw IoError("table " + where + " exists with different columns" +
                  (missing.empty() ? "" : "; missing in file: " + missing) +
                  (extra.empty() ? "" : "; not requested: " + extra));
  std::int64_t min_rows = std::numeric_limits<std::int64_t>::max(), max_rows = 0;
  std::vector<Dset> opened;
  for (size_t i = 0; i < t.cols_.size(); ++i) {
    const Column& c = t.cols_[i];
    const std::string dwhere = where + "/" + c.name;
    Dset d(H5Dopen2(group, c.name.c_str(), H5P_DEFAULT));
    if (!d.ok()) fail("cannot open column " + dwhere);
    Type ty(H5Dget_type(d.get()));
    DType dt;
    if (!ty.ok() || !to_dtype(ty.get(), dt) || dt != c.type)
      throw IoError("column " + dwhere + ": type in file differs from requested " +
                    dtype_name(c.type));
    Space sp(H5Dget_space(d.get()));
    int rank = sp.ok() ? H5Sget_simple_extent_ndims(sp.get()) : -1;
    hsize_t dims[2] = {0, 1}, maxd[2] = {0, 1};
    if (rank < 1 || rank > 2 || H5Sget_simple_extent_dims(sp.get(), dims, maxd) < 0)
      throw IoError("column " + dwhere + ": not a 1-D or 2-D dataset");
    int w = rank == 2 ? static_cast<int>(dims[1]) : 1;
    if (w != c.width || (rank == 2) != (c.width > 1))
      throw IoError("column " + dwhere + ": width in file is " + std::to_string(w) +
                    ", requested " + std::to_string(c.width));
    if (maxd[0] != H5S_UNLIMITED) throw IoError("column " + dwhere + ": not extendable");
    min_rows = std::min<std::int64_t>(min_rows, static_cast<std::int64_t>(dims[0]));
    max_rows = std::max<std::int64_t>(max_rows, static_cast<std::int64_t>(dims[0]));
    opened.push_back(std::move(d));
  }
  // The last chunk of each column is the one a flush rewrites; check it still decodes (it
  // may not if the writer was killed inside a flush).
  for (size_t i = 0; i < opened.size() && min_rows > 0; ++i) {
    const Column& c = t.cols_[i];
    Plist dcpl(H5Dget_create_plist(opened[i].get()));
    hsize_t cd[2] = {static_cast<hsize_t>(block), 1};
    if (dcpl.ok() && H5Pget_layout(dcpl.get()) == H5D_CHUNKED)
      H5Pget_chunk(dcpl.get(), 2, cd);
    const hsize_t first = (static_cast<hsize_t>(min_rows) - 1) / cd[0] * cd[0];
    hsize_t start[2] = {first, 0};
    hsize_t count[2] = {static_cast<hsize_t>(min_rows) - first, static_cast<hsize_t>(c.width)};
    std::vector<unsigned char> tmp(count[0] * count[1] * elem_size(c.type));
    Space fsp(H5Dget_space(opened[i].get()));
    Space msp(H5Screate_simple(c.width > 1 ? 2 : 1, count, nullptr));
    if (!fsp.ok() || !msp.ok() ||
        H5Sselect_hyperslab(fsp.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
        H5Dread(opened[i].get(), mem_type(c.type), msp.get(), fsp.get(), H5P_DEFAULT,
                tmp.data()) < 0)
      fail("column " + where + "/" + c.name + " is damaged: rows " + std::to_string(first) +
           ".." + std::to_string(min_rows - 1) +
           " cannot be read (writer killed inside a flush?); restore a snapshot() copy");
  }
  // Columns of unequal length (a run killed inside a block write): keep the common rows.
  if (min_rows != max_rows) {
    for (size_t i = 0; i < opened.size(); ++i) {
      hsize_t dims[2] = {static_cast<hsize_t>(min_rows), static_cast<hsize_t>(t.cols_[i].width)};
      if (H5Dset_extent(opened[i].get(), dims) < 0)
        fail("cannot equalize column lengths of " + where);
    }
  }
  for (size_t i = 0; i < opened.size(); ++i) t.st_[i].ds = opened[i].release();
  t.persisted_ = min_rows;
}

}  // namespace huauv::io
