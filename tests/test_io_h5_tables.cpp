// lib/io HDF5 tables: round trip of every type and attribute, empty tables, row consistency,
// readable errors, write rate.
#include "h5_test_util.hpp"

using namespace h5test;

TEST_F(H5Test, RoundTripAllTypesAndAttributes) {
  const std::string path = file("run.h5");
  const std::int64_t n = 10007;
  {
    H5Output out = H5Output::create(path);
    EXPECT_EQ(out.path(), path + ".partial");
    EXPECT_TRUE(fs::exists(path + ".partial"));
    Table& t = out.table("/eval", kAllCols);
    EXPECT_EQ(&t, &out.table("eval", kAllCols));  // same table, path normalized
    Table& s = out.table("/sub/deeper/traj", {{"x", DType::f64}, {"k", DType::i64, 1, "", "step"}});
    for (std::int64_t r = 0; r < n; ++r) {
      put_row(t, r);
      if (r == 1234) t.flush();  // flush at an unaligned row count
      if (r % 3 == 0) {
        s.put(s.col("k"), r);
        if (r == 999) out.flush();  // flush with a half-filled row pending
        s.put(s.col("x"), 0.5 * r);
        s.end_row();
      }
    }
    EXPECT_EQ(t.rows(), n);
    EXPECT_EQ(s.rows(), (n + 2) / 3);
    out.set_attr("/", "name", std::string("héllo wörld ✓"));
    out.set_attr("/", "cstr", "plain");
    out.set_attr("/", "seed", std::int64_t{-42});
    out.set_attr("/", "count", 7);          // int -> int64
    out.set_attr("/", "big", std::uint64_t{1} << 62);
    out.set_attr("/", "pi", 3.141592653589793);
    out.set_attr("/", "vec", std::vector<double>{1.0, -0.0, 1e-310, 2.5});
    out.set_attr("/", "empty", std::vector<double>{});
    out.set_attr("/eval", "episodes", 17);
    out.set_attr("/eval/pos", "frame", "ENU");
    out.set_attr("/new/group", "made", 1);  // creates the group
    out.set_attr("/", "pi", 3.0);           // replace (also with another type below)
    out.set_attr("/", "cstr", 5);
    EXPECT_EQ(out.get_attr_string("/", "name"), "héllo wörld ✓");
    EXPECT_EQ(out.get_attr_int("/", "complete"), 0);
    out.commit(true);
    EXPECT_FALSE(out.is_open());
  }
  EXPECT_FALSE(fs::exists(path + ".partial"));
  ASSERT_TRUE(fs::exists(path));

  H5Reader rd(path);
  EXPECT_EQ(rd.get_attr_int("/", "complete"), 1);
  EXPECT_EQ(rd.get_attr_int("/", "io_format_version"), 3);
  EXPECT_EQ(rd.get_attr_string("/", "name"), "héllo wörld ✓");
  EXPECT_EQ(rd.get_attr_int("/", "cstr"), 5);
  EXPECT_EQ(rd.get_attr_int("/", "seed"), -42);
  EXPECT_EQ(rd.get_attr_int("/", "count"), 7);
  EXPECT_EQ(rd.get_attr_int("/", "big"), std::int64_t{1} << 62);
  EXPECT_EQ(rd.get_attr_double("/", "pi"), 3.0);
  EXPECT_EQ(rd.get_attr_double("/", "seed"), -42.0);  // ints read as double
  auto vec = rd.get_attr_doubles("/", "vec");
  ASSERT_EQ(vec.size(), 4u);
  EXPECT_TRUE(same_bits(vec[1], -0.0));
  EXPECT_TRUE(same_bits(vec[2], 1e-310));
  EXPECT_TRUE(rd.get_attr_doubles("/", "empty").empty());
  EXPECT_EQ(rd.get_attr_int("/eval", "episodes"), 17);
  EXPECT_EQ(rd.get_attr_string("/eval/pos", "frame"), "ENU");
  EXPECT_EQ(rd.get_attr_string("/eval/pos", "unit"), "m");
  EXPECT_EQ(rd.get_attr_string("/eval/pos", "doc"), "position x, y, z");
  EXPECT_EQ(rd.get_attr_string("/eval/f", "unit"), "");
  EXPECT_EQ(rd.get_attr_int("/new/group", "made"), 1);
  EXPECT_TRUE(rd.has_attr("/", "vec"));
  EXPECT_FALSE(rd.has_attr("/", "nope"));
  EXPECT_FALSE(rd.has_attr("/no/such", "nope"));

  // Creation order is kept for tables and columns.
  EXPECT_EQ(rd.tables(), (std::vector<std::string>{"/eval", "/sub/deeper/traj"}));
  EXPECT_EQ(rd.groups("/"), (std::vector<std::string>{"eval", "sub", "new"}));
  std::vector<std::string> names;
  for (const auto& c : kAllCols) names.push_back(c.name);
  EXPECT_EQ(rd.datasets("/eval"), names);

  EXPECT_EQ(rd.rows("/eval/t"), n);
  EXPECT_EQ(rd.width("/eval/t"), 1);
  EXPECT_EQ(rd.width("/eval/bits"), 5);
  for (const auto& c : kAllCols) {
    EXPECT_EQ(rd.dtype("/eval/" + c.name), c.type) << c.name;
    EXPECT_EQ(rd.rows("/eval/" + c.name), n) << c.name;
  }
  check_rows(rd, "/eval", 0, n);

  auto k = rd.read_i64("/sub/deeper/traj/k");
  auto x = rd.read_f64("/sub/deeper/traj/x");
  ASSERT_EQ(k.size(), static_cast<size_t>((n + 2) / 3));
  ASSERT_EQ(x.size(), k.size());
  for (size_t j = 0; j < k.size(); ++j) {
    ASSERT_EQ(k[j], static_cast<std::int64_t>(3 * j));
    ASSERT_EQ(x[j], 0.5 * static_cast<double>(3 * j));
  }
  // read_f64 of a 2-D column / read_i64 of a float column are refused with a message.
  EXPECT_NE(error_of([&] { rd.read_f64("/eval/pos"); }).find("2-D"), std::string::npos);
  EXPECT_NE(error_of([&] { rd.read_i64("/eval/t"); }).find("not an integer"), std::string::npos);
}

TEST_F(H5Test, EmptyTableAndZeroRows) {
  const std::string path = file("empty.h5");
  {
    H5Output out = H5Output::create(path);
    out.table("/e", {{"a", DType::f64}, {"v", DType::f32, 3}});
    out.commit(false);
  }
  H5Reader rd(path);
  EXPECT_EQ(rd.get_attr_int("/", "complete"), 0);
  EXPECT_EQ(rd.rows("/e/a"), 0);
  EXPECT_EQ(rd.width("/e/v"), 3);
  EXPECT_TRUE(rd.read_f64("/e/a").empty());
  EXPECT_EQ(rd.read_f64_2d("/e/v").rows, 0);
}

TEST_F(H5Test, RowConsistencyErrors) {
  H5Output out = H5Output::create(file("err.h5"));
  Table& t = out.table("/eval", {{"a", DType::f64}, {"b", DType::i32}, {"v", DType::f64, 3}});
  t.put(0, 1.0);
  std::string e = error_of([&] { t.end_row(); });
  EXPECT_NE(e.find("/eval"), std::string::npos) << e;
  EXPECT_NE(e.find("b, v"), std::string::npos) << e;
  EXPECT_EQ(t.rows(), 0);
  // The partial row was discarded: a full row works again.
  t.put(0, 1.0);
  t.put(1, 2);
  e = error_of([&] { t.put(0, 3.0); });
  EXPECT_NE(e.find("second value"), std::string::npos) << e;
  e = error_of([&] { t.put(2, std::vector<double>{1, 2}); });
  EXPECT_NE(e.find("width is 3"), std::string::npos) << e;
  e = error_of([&] { t.put(2, 1.0); });
  EXPECT_NE(e.find("width is 3"), std::string::npos) << e;
  e = error_of([&] { t.put(3, 1.0); });
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  t.put(2, std::array<double, 3>{1, 2, 3});
  t.end_row();
  EXPECT_EQ(t.rows(), 1);
  // Conversions must be exact.
  e = error_of([&] { t.put(1, 1.5); });
  EXPECT_NE(e.find("not representable as int32"), std::string::npos) << e;
  EXPECT_THROW(t.put(1, std::int64_t{1} << 40), IoError);
  EXPECT_THROW(t.put(1, std::nan("")), IoError);
  t.put(1, 7.0);  // integral double is fine
  Table& u = out.table("/u", {{"x", DType::u8}});
  EXPECT_THROW(u.put(0, 256), IoError);
  EXPECT_THROW(u.put(0, -1), IoError);
  u.put(0, 255);
  u.end_row();
  // Unknown column
  e = error_of([&] { t.col("c"); });
  EXPECT_NE(e.find("no column 'c'"), std::string::npos) << e;
  EXPECT_NE(e.find("a, b, v"), std::string::npos) << e;
  // Bad table definitions
  EXPECT_THROW(out.table("/x", {}), IoError);
  EXPECT_THROW(out.table("/x", {{"a", DType::f64}, {"a", DType::f64}}), IoError);
  EXPECT_THROW(out.table("/x", {{"a/b", DType::f64}}), IoError);
  EXPECT_THROW(out.table("/x", {{"a", DType::f64, 0}}), IoError);
  EXPECT_THROW(out.table("/", {{"a", DType::f64}}), IoError);
  EXPECT_THROW(out.table("/eval", {{"a", DType::f64}}), IoError);  // reopened differently
  EXPECT_THROW(t.truncate(5), IoError);
  // close() is for append files
  EXPECT_NE(error_of([&] { out.close(); }).find("commit"), std::string::npos);
  out.commit(true);
  EXPECT_THROW(t.put(0, 1.0), IoError);
  EXPECT_THROW(out.commit(true), IoError);
  EXPECT_THROW(out.set_attr("/", "x", 1), IoError);
}

TEST_F(H5Test, BadPathErrorsAreReadable) {
  ::testing::internal::CaptureStderr();
  std::string e = error_of([&] { H5Output::create(file("no/such/dir/x.h5")); });
  EXPECT_NE(e.find(file("no/such/dir/x.h5.partial")), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;

  e = error_of([&] { H5Output::open_append(file("missing.h5")); });
  EXPECT_NE(e.find(file("missing.h5")), std::string::npos) << e;
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;

  { std::ofstream(file("junk.h5")) << "not an hdf5 file"; }
  e = error_of([&] { H5Reader r(file("junk.h5")); });
  EXPECT_NE(e.find(file("junk.h5")), std::string::npos) << e;
  EXPECT_NE(e.find("HDF5:"), std::string::npos) << e;  // translated HDF5 stack
  e = error_of([&] { H5Output::open_append(file("junk.h5")); });
  EXPECT_NE(e.find("cannot open " + file("junk.h5")), std::string::npos) << e;

  // A directory where the .partial should go
  fs::create_directories(file("d.h5.partial"));
  e = error_of([&] { H5Output::create(file("d.h5")); });
  EXPECT_NE(e.find("cannot create " + file("d.h5.partial")), std::string::npos) << e;

  if (::geteuid() != 0) {
    fs::create_directories(file("ro"));
    fs::permissions(file("ro"), fs::perms::owner_read | fs::perms::owner_exec);
    e = error_of([&] { H5Output::create(file("ro/x.h5")); });
    EXPECT_NE(e.find("permission denied"), std::string::npos) << e;
    fs::permissions(file("ro"), fs::perms::owner_all);
  }

  H5Output out = H5Output::create(file("ok.h5"));
  out.table("/t", {{"a", DType::f64}});
  e = error_of([&] { out.get_attr_int("/", "nope"); });
  EXPECT_NE(e.find("'nope'"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  e = error_of([&] { out.get_attr_int("/nowhere", "x"); });
  EXPECT_NE(e.find("/nowhere"), std::string::npos) << e;
  e = error_of([&] { out.get_attr_string("/", "complete"); });
  EXPECT_NE(e.find("not a string"), std::string::npos) << e;
  e = error_of([&] { out.table("/t/a", {{"b", DType::f64}}); });
  EXPECT_NE(e.find("/t/a"), std::string::npos) << e;
  out.commit(true);
  H5Reader rd(file("ok.h5"));
  e = error_of([&] { rd.read_f64("/t/zz"); });
  EXPECT_NE(e.find("/t/zz"), std::string::npos) << e;
  std::string err_out = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err_out, "") << "HDF5 printed its error stack";
}

// Not a correctness test: prints the write rate of a 20-column float64 table.
TEST_F(H5Test, Throughput20Columns) {
  std::vector<Column> cols;
  for (int c = 0; c < 20; ++c) cols.push_back({std::string(1, 'c').append(std::to_string(c)), DType::f64});
  const std::int64_t n = 200000;
  const std::string path = file("speed.h5");
  auto t0 = std::chrono::steady_clock::now();
  {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/eval", cols);
    for (std::int64_t r = 0; r < n; ++r) {
      for (int c = 0; c < 20; ++c) t.put(c, std::sin(0.01 * r) + c * 1e-3 * r);
      t.end_row();
    }
    out.commit(true);
  }
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ rate     ] %lld rows x 20 f64 columns in %.3f s = %.0f rows/s, file %.1f MB\n",
              static_cast<long long>(n), s, n / s, fs::file_size(path) / 1e6);
  EXPECT_EQ(H5Reader(path).rows("/eval/c19"), n);
}
