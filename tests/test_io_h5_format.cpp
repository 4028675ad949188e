// lib/io HDF5 file format 3: h5py reads it; checksums make a damaged file a BadFileError
// naming the file and the object; files of format 1 (older binaries) are still read.
#include <functional>
#include <utility>

#include "h5_test_util.hpp"

using namespace h5test;

// Python: h5py reads the file: string attributes as bytes (fixed-length), columns in order,
// Fletcher32 on every column; the example reader runs.
TEST_F(H5Test, H5pyReadsFile) {
  if (!have_h5py())
    GTEST_SKIP() << "no /usr/bin/python3 with h5py";
  const std::string path = file("py.h5");
  {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/eval", {{"z", DType::f64}, {"a", DType::i32}, {"v", DType::f32, 2}});
    for (int r = 0; r < 5; ++r) {
      t.put(0, r * 0.25);
      t.put(1, r);
      t.put(2, std::array<float, 2>{1.f * r, 2.f * r});
      t.end_row();
    }
    out.set_attr("/", "name", "héllo");
    out.commit(true);
  }
  const std::string py = file("check.py");
  std::ofstream(py) << "import h5py, sys\n"
                       "f = h5py.File(sys.argv[1], 'r')\n"
                       "assert isinstance(f.attrs['name'], bytes), type(f.attrs['name'])\n"
                       "assert f.attrs['name'].decode() == 'héllo'\n"
                       "assert f.libver[0] == 'v108', f.libver\n"
                       "assert all(f['eval'][c].fletcher32 for c in f['eval'])\n"
                       "assert int(f.attrs['complete']) == 1\n"
                       "assert list(f['eval']) == ['z', 'a', 'v'], list(f['eval'])\n"
                       "assert f['eval/v'].attrs['unit'] == b''\n"
                       "assert f['eval/v'].shape == (5, 2)\n"
                       "assert f['eval/a'].dtype == 'int32'\n"
                       "assert list(f['eval/z'][:]) == [0, 0.25, 0.5, 0.75, 1.0]\n";
  EXPECT_EQ(std::system(("/usr/bin/python3 " + py + " " + path).c_str()), 0);
  const std::string script = std::string(HUAUV_SOURCE_DIR) + "/scripts/read_h5_example.py";
  EXPECT_EQ(std::system(("/usr/bin/python3 " + script + " " + path + " > " + file("out.txt")).c_str()), 0);
  std::string printed = slurp(file("out.txt"));
  EXPECT_NE(printed.find("/eval"), std::string::npos) << printed;
  EXPECT_NE(printed.find("v_1"), std::string::npos) << printed;
}

namespace {

// A file as huauv writes it now: table /t of two f64 columns over three chunks (rows 2 x 4096 + 100), value
// r + 0.5 and -r in row r, and the root attributes name and count.
constexpr std::int64_t kRows = 2 * 4096 + 100;
void write_table_file(const std::string& path) {
  H5Output out = H5Output::create(path);
  Table& t = out.table("/t", {{"a", DType::f64}, {"b", DType::f64}});
  for (std::int64_t r = 0; r < kRows; ++r) {
    t.put(0, r + 0.5);
    t.put(1, -static_cast<double>(r));
    t.end_row();
  }
  out.set_attr("/", "name", std::string(300, 'x'));
  out.set_attr("/", "count", 7);
  out.commit(true);
}

// Byte offset and size of chunk i of a dataset.
std::pair<haddr_t, hsize_t> chunk_at(const std::string& path, const std::string& ds, hsize_t i) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, ds.c_str(), H5P_DEFAULT);
  hid_t sp = H5Dget_space(d);
  haddr_t addr = 0;
  hsize_t size = 0, off[1];
  unsigned mask = 0;
  EXPECT_GE(H5Dget_chunk_info(d, sp, i, off, &mask, &addr, &size), 0);
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  return {addr, size};
}

void flip(const std::string& path, std::uint64_t at, unsigned bits = 0x5a) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(at));
  char c = 0;
  f.read(&c, 1);
  c = static_cast<char>(c ^ bits);
  f.seekp(static_cast<std::streamoff>(at));
  f.write(&c, 1);
}

std::string bad_file_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const BadFileError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not a BadFileError: ") + e.what() + ">";
  }
  return "<no error>";
}

}  // namespace

// What format 3 is made of: the 1.8 superblock and object headers (checksummed), 1.10's chunk
// index for one growing dimension (an extensible array, checksummed; not the v1 B-tree), Fletcher32
// after shuffle and deflate on every column, fixed-length string attributes.
TEST_F(H5Test, FormatThreeCarriesChecksums) {
  const std::string path = file("f3.h5");
  write_table_file(path);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  H5F_info2_t info;
  ASSERT_GE(H5Fget_info2(f, &info), 0);
  EXPECT_EQ(info.super.version, 2u);  // the 1.8 format (0: 1.0, no checksums; 3: 1.10's)
  hid_t d = H5Dopen2(f, "/t/a", H5P_DEFAULT);
  H5D_chunk_index_t index;
  ASSERT_GE(H5Dget_chunk_index_type(d, &index), 0);
  EXPECT_EQ(index, H5D_CHUNK_IDX_EARRAY);
  hid_t dcpl = H5Dget_create_plist(d);
  ASSERT_EQ(H5Pget_nfilters(dcpl), 3);
  const auto filter = [&](unsigned i) {
    unsigned flags = 0;
    size_t n = 0;  // no parameters wanted
    return H5Pget_filter2(dcpl, i, &flags, &n, nullptr, 0, nullptr, nullptr);
  };
  EXPECT_EQ(filter(0), H5Z_FILTER_SHUFFLE);
  EXPECT_EQ(filter(1), H5Z_FILTER_DEFLATE);
  EXPECT_EQ(filter(2), H5Z_FILTER_FLETCHER32);
  hid_t a = H5Aopen(f, "name", H5P_DEFAULT);
  hid_t ty = H5Aget_type(a);
  EXPECT_EQ(H5Tis_variable_str(ty), 0);
  EXPECT_EQ(H5Tget_size(ty), 300u);
  for (hid_t id : {ty}) H5Tclose(id);
  H5Aclose(a);
  H5Pclose(dcpl);
  H5Dclose(d);
  H5Fclose(f);
  H5Reader rd(path);
  EXPECT_EQ(rd.get_attr_int("/", "io_format_version"), 3);
  EXPECT_EQ(rd.get_attr_string("/", "name"), std::string(300, 'x'));
}

// Strings of any length round-trip, the empty one included (stored as one NUL), and one past
// the 64 KiB of an object header message (dense attribute storage, format 2 only).
TEST_F(H5Test, StringAttributesRoundTrip) {
  const std::string path = file("s.h5");
  const std::string big(100000, 'y'), utf = "héllo ✓";
  {
    H5Output out = H5Output::create(path);
    out.set_attr("/", "empty", std::string());
    out.set_attr("/", "utf", utf);
    out.set_attr("/", "big", big);
    out.set_attr("/g", "x", "short");
    out.set_attr("/g", "x", "a longer value than before");  // replaced with another size
    out.commit(true);
  }
  H5Reader rd(path);
  EXPECT_EQ(rd.get_attr_string("/", "empty"), "");
  EXPECT_EQ(rd.get_attr_string("/", "utf"), utf);
  EXPECT_EQ(rd.get_attr_string("/", "big"), big);
  EXPECT_EQ(rd.get_attr_string("/g", "x"), "a longer value than before");
}

// A byte flipped in a chunk: that column's read is a BadFileError naming the file and the
// column, never other numbers; the other column reads exactly.
TEST_F(H5Test, DamagedChunkIsRefused) {
  const std::string path = file("d.h5");
  write_table_file(path);
  const auto [at, size] = chunk_at(path, "/t/a", 1);
  ASSERT_GT(size, 8u);
  flip(path, at + size / 2);
  H5Reader rd(path);
  const std::string e = bad_file_error([&] { rd.read_f64("/t/a"); });
  EXPECT_NE(e.find(path + ":/t/a"), std::string::npos) << e;
  EXPECT_NE(e.find("HDF5:"), std::string::npos) << e;
  const auto b = rd.read_f64("/t/b");
  ASSERT_EQ(b.size(), static_cast<size_t>(kRows));
  for (std::int64_t r = 0; r < kRows; ++r) ASSERT_EQ(b[r], -static_cast<double>(r)) << r;
  // The damage in the checksum itself (the chunk's last 4 bytes) is found as well.
  const std::string p2 = file("d2.h5");
  write_table_file(p2);
  const auto [at2, size2] = chunk_at(p2, "/t/b", 0);
  flip(p2, at2 + size2 - 1);
  H5Reader rd2(p2);
  EXPECT_NE(bad_file_error([&] { rd2.read_f64("/t/b"); }).find(p2 + ":/t/b"), std::string::npos);
}

// A bit flipped in a chunk index, in chunk 0's filter mask of /t/a: the chunk itself is intact,
// so Fletcher32 passes, and the index block's own checksum refuses it. (Format 2's v1 B-tree
// had none: one damaged byte of a chunk's coordinates read the column as zeros, without an
// error; h5_corruption_check.py --seed 3.) The index block ("EAIB", HDF5's H5EAiblock.c) holds,
// after signature, version, client and header address (14 bytes), each chunk's address (8),
// stored size (3 bytes for a 32 KiB chunk: 1 + (log2(32768) + 8) / 8, H5Dearray.c) and mask (4).
TEST_F(H5Test, DamagedChunkIndexIsRefused) {
  const std::string path = file("i.h5");
  write_table_file(path);
  const auto [addr, size] = chunk_at(path, "/t/a", 0);
  std::string raw = slurp(path);
  const auto le = [](std::uint64_t v, int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
    return s;
  };
  std::uint64_t block = std::string::npos;
  for (auto at = raw.find("EAIB"); at != std::string::npos; at = raw.find("EAIB", at + 1))
    if (raw.compare(at + 14, 8, le(addr, 8)) == 0) block = at;
  ASSERT_NE(block, std::string::npos) << "no extensible-array index block points at chunk 0";
  ASSERT_EQ(raw.substr(block + 22, 3), le(size, 3));
  ASSERT_EQ(raw.substr(block + 25, 4), std::string(4, '\0'));  // no filter skipped
  flip(path, block + 25, 0x01);
  H5Reader rd(path);
  const std::string e = bad_file_error([&] { rd.read_f64("/t/a"); });
  EXPECT_NE(e.find(path + ":/t/a"), std::string::npos) << e;
  const auto b = rd.read_f64("/t/b");
  ASSERT_EQ(b.size(), static_cast<size_t>(kRows));
  for (std::int64_t r = 0; r < kRows; ++r) ASSERT_EQ(b[r], -static_cast<double>(r)) << r;
}

// A byte flipped in the root object header (its attributes live there) or in the superblock,
// and a file cut short: the file does not open or the attribute is refused, naming the file.
TEST_F(H5Test, DamagedHeaderAndTruncatedFileAreRefused) {
  ::testing::internal::CaptureStderr();
  const std::string path = file("h.h5");
  write_table_file(path);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  H5O_info_t oi;
  ASSERT_GE(H5Oget_info2(f, &oi, H5O_INFO_BASIC), 0);
  H5Fclose(f);
  const std::string raw = slurp(path);
  const std::uint64_t name_at = raw.find(std::string(300, 'x'));  // the attribute's value
  ASSERT_NE(name_at, std::string::npos);
  struct Case {
    const char* what;
    std::uint64_t at;
  };
  for (const Case& c : {Case{"superblock", 20}, Case{"root header", oi.addr + 6},
                        Case{"attribute value", name_at + 150}}) {
    const std::string p = file(std::string("h_") + std::to_string(c.at) + ".h5");
    fs::copy_file(path, p);
    flip(p, c.at);
    const std::string e = bad_file_error([&] {
      H5Reader rd(p);
      rd.get_attr_string("/", "name");
    });
    EXPECT_NE(e.find(p), std::string::npos) << c.what << ": " << e;
  }
  for (std::uint64_t n : {std::uint64_t{0}, std::uint64_t{100}, raw.size() / 2, raw.size() - 1}) {
    const std::string p = file("cut" + std::to_string(n) + ".h5");
    std::ofstream(p, std::ios::binary) << raw.substr(0, n);
    const std::string e = bad_file_error([&] { H5Reader rd(p); rd.read_f64("/t/a"); });
    EXPECT_NE(e.find(p), std::string::npos) << n << ": " << e;
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "HDF5 printed its error stack";
}

// tests/data/h5_format1_eval.h5 was written by huauv before format 2 (commit 5e287fd:
// `huauv eval default --trials 3 --seed 0 --no-trajectories`): the 1.0 format, variable-length
// strings, no Fletcher32. It still reads, with the values of that run (3 arrivals in 99 steps,
// t_air 14.32 s: its summary line), and appending to it keeps its format.
TEST_F(H5Test, ReadsFormatOneFiles) {
  const std::string src = std::string(HUAUV_SOURCE_DIR) + "/tests/data/h5_format1_eval.h5";
  {
    H5Reader rd(src);
    EXPECT_EQ(rd.get_attr_int("/", "io_format_version"), 1);
    EXPECT_EQ(rd.get_attr_string("/", "kind"), "eval");
    EXPECT_EQ(rd.get_attr_string("/", "method"), "lee");
    EXPECT_EQ(rd.get_attr_string("/", "checkpoint"), "");
    EXPECT_EQ(rd.get_attr_int("/", "trials_completed"), 3);
    EXPECT_EQ(rd.read_i64("/eval/steps"), (std::vector<std::int64_t>{99, 99, 99}));
    EXPECT_EQ(rd.read_i64("/eval/success"), (std::vector<std::int64_t>{1, 1, 1}));
    for (double t : rd.read_f64("/eval/t_air")) EXPECT_NEAR(t, 14.32, 1e-9);
  }
  const std::string path = file("old.h5");
  fs::copy_file(src, path);
  {
    H5Output out = H5Output::open_append(path);
    out.set_attr("/", "note", "appended");
    Table& t = out.table("/eval", {{"trial", DType::i32}, {"seed", DType::i64}, {"success", DType::i32},
                                   {"outcome", DType::i32}, {"collision_cause", DType::i32}, {"t_air", DType::f64},
                                   {"t_under", DType::f64}, {"steps", DType::i32}, {"final_distance", DType::f64},
                                   {"alpha", DType::f64}, {"updates", DType::i64}});
    EXPECT_EQ(t.rows(), 3);
    out.commit(true);
  }
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  H5F_info2_t info;
  ASSERT_GE(H5Fget_info2(f, &info), 0);
  EXPECT_EQ(info.super.version, 0u);
  H5Fclose(f);
  H5Reader rd(path);
  EXPECT_EQ(rd.get_attr_string("/", "note"), "appended");
  EXPECT_EQ(rd.get_attr_string("/", "kind"), "eval");
  EXPECT_EQ(rd.read_i64("/eval/steps"), (std::vector<std::int64_t>{99, 99, 99}));
}

// HDF5 1.10 walks a global heap's objects by their sizes, unchecked. In h5_format1_eval.h5 the
// one heap (byte 384, 4096 bytes) starts with object 1 (header at 400, 3454 bytes) and ends
// with its free space (object 0, header at 4448, 32 bytes). A free space of size 0 never moves
// the walk on: HDF5 hangs in H5Aread for good (a fuzzer's find, `huauv report`): the driver
// refuses the heap's read. Object 1 at 5000 bytes overruns the heap, and H5HG_read would copy
// from past it: the header check refuses the root's attribute that points into it.
TEST_F(H5Test, FormatOneHeapsThatHdf5WouldMisreadAreRefused) {
  const std::string src = std::string(HUAUV_SOURCE_DIR) + "/tests/data/h5_format1_eval.h5";
  const std::string bytes = slurp(src);
  const auto u64_at = [&](std::size_t at) {
    std::uint64_t v;
    std::memcpy(&v, bytes.data() + at, 8);
    return v;
  };
  ASSERT_EQ(bytes.compare(384, 4, "GCOL"), 0);
  ASSERT_EQ(u64_at(392), 4096u);
  ASSERT_EQ(bytes[400], 1);
  ASSERT_EQ(u64_at(408), 3454u);
  ASSERT_EQ(bytes[4448], 0);
  ASSERT_EQ(u64_at(4456), 32u);
  int n = 0;
  for (const auto& [at, value] : {std::pair<std::size_t, std::uint64_t>{4456, 0}, {408, 5000}}) {
    std::string damaged = bytes;
    std::memcpy(damaged.data() + at, &value, 8);
    const std::string p = file("heap" + std::to_string(n++) + ".h5");
    std::ofstream(p, std::ios::binary) << damaged;
    if (at == 4456) {
      H5Reader rd(p);  // the heap is read with the first string
      EXPECT_EQ(rd.read_i64("/eval/steps"), (std::vector<std::int64_t>{99, 99, 99}));
      const std::string e = bad_file_error([&] { rd.get_attr_string("/", "kind"); });
      EXPECT_NE(e.find("cannot read " + p), std::string::npos) << at << ": " << e;
      EXPECT_NE(e.find("kind"), std::string::npos) << at << ": " << e;
    } else {  // the root's header, checked when the file opens
      const std::string e = bad_file_error([&] { H5Reader(p).read_i64("/eval/steps"); });
      EXPECT_NE(e.find(p + ": /: corrupt object header (attribute's variable-length value past its global heap)"),
                std::string::npos) << at << ": " << e;
    }
  }
}

// A version-1 header is read only if every message in it is one huauv writes, in a form huauv
// writes: the damage HDF5 1.10 would decode unchecked is refused by name. The root header of a
// format-1 eval file (superblock 0: its address at byte 64) holds two continuations, group info,
// link info and two attributes; each damage below is one field of the first attribute's message.
TEST_F(H5Test, FormatOneMessagesOutsideWhatHuauvWritesAreRefused) {
  const std::string bytes = slurp(std::string(HUAUV_SOURCE_DIR) + "/tests/data/h5_format1_eval.h5");
  ASSERT_EQ(bytes[8], 0);  // superblock version 0, 8-byte addresses and lengths
  std::uint64_t root = 0;
  std::memcpy(&root, bytes.data() + 64, 8);
  ASSERT_EQ(bytes[root], 1);  // a version-1 header: messages from byte 16, 8-byte message heads
  std::size_t attr = root + 16;
  while (static_cast<unsigned char>(bytes[attr]) != 0x0C) attr += 8 + static_cast<unsigned char>(bytes[attr + 2]);
  ASSERT_EQ(bytes[attr + 8], 1);  // attribute message version 1: the datatype after the name, padded to 8
  const std::size_t name_size = static_cast<unsigned char>(bytes[attr + 10]);
  const std::size_t datatype = attr + 8 + 8 + (name_size + 7) / 8 * 8;
  const struct {
    std::size_t at;
    char value;
    const char* why;
  } damage[] = {
      {attr, 0x07, "message type 7, which huauv never writes"},      // an external file list
      {attr + 4, 0x02, "message flags 2 (shared or unknown)"},        // a shared message
      {datatype, 0x16, "attribute's datatype class 6, which huauv never writes"},  // a compound
  };
  ASSERT_EQ(static_cast<unsigned char>(bytes[datatype]) >> 4, 1);  // datatype version 1
  int n = 0;
  for (const auto& d : damage) {
    std::string damaged = bytes;
    damaged[d.at] = d.value;
    const std::string p = file("message" + std::to_string(n++) + ".h5");
    std::ofstream(p, std::ios::binary) << damaged;
    const std::string e = bad_file_error([&] { H5Reader(p).read_i64("/eval/steps"); });
    EXPECT_NE(e.find(p + ": /: corrupt object header (" + d.why + ")"), std::string::npos) << e;
  }
}

// Version-1 object headers (format 1) carry no checksum, and HDF5 1.10 copies an attribute's
// value, a fill value and a compact dataset's data by sizes read from inside their messages,
// unchecked (a fuzzer's find: an attribute's value read from past the header). A file HDF5
// writes with its earliest format (superblock 0, version-1 headers) holds all three on one
// dataset; each size, enlarged past its message, is refused naming the object; undamaged, it reads.
TEST_F(H5Test, FormatOneHeadersThatHdf5WouldOverrunAreRefused) {
  const std::string src = file("v1.h5");
  {
    hid_t f = H5Fcreate(src.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t n = 4;
    hid_t space = H5Screate_simple(1, &n, nullptr);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_layout(dcpl, H5D_COMPACT);
    const std::int64_t fill = -7;
    H5Pset_fill_value(dcpl, H5T_STD_I64LE, &fill);
    hid_t d = H5Dcreate2(f, "c", H5T_STD_I64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    const std::int64_t v[4] = {1, 2, 3, 4};
    H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
    const hsize_t two = 2;
    hid_t aspace = H5Screate_simple(1, &two, nullptr);
    hid_t a = H5Acreate2(d, "a", H5T_IEEE_F64LE, aspace, H5P_DEFAULT, H5P_DEFAULT);
    const double av[2] = {0.5, 1.5};
    H5Awrite(a, H5T_NATIVE_DOUBLE, av);
    H5Aclose(a);
    H5Sclose(aspace);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(f);
  }
  H5O_info_t info;
  {
    hid_t f = H5Fopen(src.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(H5Oget_info_by_name2(f, "c", &info, H5O_INFO_BASIC, H5P_DEFAULT), 0);
    H5Fclose(f);
  }
  const std::string bytes = slurp(src);
  const auto u16_at = [&](std::size_t at) { return std::uint16_t(std::uint8_t(bytes[at]) | std::uint8_t(bytes[at + 1]) << 8); };
  ASSERT_EQ(bytes[info.addr], 1);  // a version-1 header: messages from +16, 8-byte aligned
  std::uint32_t chunk = 0;
  std::memcpy(&chunk, bytes.data() + info.addr + 8, 4);
  std::size_t fill_at = 0, layout_at = 0, attr_at = 0;  // message bodies
  for (std::size_t p = info.addr + 16; p + 8 <= info.addr + 16 + chunk; p += 8 + u16_at(p + 2)) {
    const unsigned type = u16_at(p);
    if (type == 0x0005) fill_at = p + 8;
    if (type == 0x0008) layout_at = p + 8;
    if (type == 0x000C) attr_at = p + 8;
  }
  ASSERT_TRUE(fill_at && layout_at && attr_at);
  {
    H5Reader rd(src);
    EXPECT_EQ(rd.read_i64("/c"), (std::vector<std::int64_t>{1, 2, 3, 4}));
    EXPECT_EQ(rd.get_attr_doubles("/c", "a"), (std::vector<double>{0.5, 1.5}));
  }
  // The fill value message, version 2: version, allocation and write times, defined, size (4 bytes).
  ASSERT_EQ(bytes[fill_at], 2);
  ASSERT_EQ(bytes[fill_at + 3], 1);
  // The layout, version 3, compact: version, class 0, size (2 bytes) of the data that follows.
  ASSERT_EQ(bytes[layout_at], 3);
  ASSERT_EQ(bytes[layout_at + 1], 0);
  ASSERT_EQ(u16_at(layout_at + 2), 32);
  // The attribute, version 1: name, datatype and dataspace each padded to 8 bytes; the
  // dataspace (version 1) has its dimensions from its byte 8.
  ASSERT_EQ(bytes[attr_at], 1);
  const auto pad8 = [](std::size_t k) { return (k + 7) / 8 * 8; };
  const std::size_t dims_at = attr_at + 8 + pad8(u16_at(attr_at + 2)) + pad8(u16_at(attr_at + 4)) + 8;
  ASSERT_EQ(bytes[dims_at], 2);
  struct Damage {
    std::size_t at;
    std::uint32_t value;
    int width;
    const char* why;
  };
  const Damage damages[] = {{fill_at + 4, 4096, 4, "fill value past its message"},
                            {layout_at + 2, 4096, 2, "compact dataset's data past its message"},
                            {dims_at, 4096, 4, "attribute value past its message"}};
  int n = 0;
  for (const Damage& d : damages) {
    std::string damaged = bytes;
    std::memcpy(damaged.data() + d.at, &d.value, d.width);
    const std::string p = file("v1_" + std::to_string(n++) + ".h5");
    std::ofstream(p, std::ios::binary) << damaged;
    H5Reader rd(p);
    const std::string e = bad_file_error([&] { rd.read_i64("/c"); rd.get_attr_doubles("/c", "a"); });
    EXPECT_NE(e.find(p + ": /c: corrupt object header (" + d.why + ")"), std::string::npos) << d.why << ": " << e;
  }
}

// A fuzzer's find (tests/data/fuzz/h5/column_larger_than_file, a damaged format-1 training file):
// /episodes/env_steps claims 8,796,093,022,210 rows in a file of 55,221 bytes, and the reader
// allocated 64 TiB for them. huauv writes every value of its columns, deflated, and deflate
// packs at most 1032 bytes into one, so a column that claims more values than that is refused
// before anything is allocated; the undamaged columns beside it still read.
TEST_F(H5Test, ColumnClaimingMoreValuesThanTheFileHoldsIsRefused) {
  const std::string p = std::string(HUAUV_SOURCE_DIR) + "/tests/data/fuzz/h5/column_larger_than_file";
  H5Reader rd(p);
  EXPECT_EQ(rd.read_i64("/episodes/episode").size(), 2u);
  const std::string e = bad_file_error([&] { rd.read_i64("/episodes/env_steps"); });
  EXPECT_NE(e.find(p + ":/episodes/env_steps claims 8796093022210 x 1 values, more than a file of 55221 bytes can hold (damaged)"), std::string::npos) << e;
  EXPECT_NE(bad_file_error([&] { rd.rows("/episodes/env_steps"); }).find("can hold (damaged)"), std::string::npos);
}
