// lib/io HDF5 life cycle: atomic create and abandon, runs killed after a flush (create and
// append), snapshots, a damaged tail detected on resume.
#include "h5_test_util.hpp"

using namespace h5test;

TEST_F(H5Test, AbandonNeverTouchesExistingFinalFile) {
  const std::string path = file("keep.h5");
  {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/eval", kAllCols);
    for (int r = 0; r < 10; ++r) put_row(t, r);
    out.set_attr("/", "generation", 1);
    out.commit(true);
  }
  const std::string before = slurp(path);
  const auto mtime = fs::last_write_time(path);
  ASSERT_FALSE(before.empty());

  // 1. explicit abandon
  {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/eval", kAllCols);
    for (int r = 0; r < 5000; ++r) put_row(t, r + 100);
    out.flush();
    EXPECT_TRUE(fs::exists(path + ".partial"));
    out.abandon();
    EXPECT_FALSE(fs::exists(path + ".partial"));
    EXPECT_THROW(out.flush(), IoError);
    EXPECT_THROW(put_row(t, 0), IoError);  // table reference stays valid, but closed
  }
  EXPECT_EQ(slurp(path), before);

  // 2. failure: exception unwinds past an uncommitted output
  try {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/eval", kAllCols);
    for (int r = 0; r < 5000; ++r) put_row(t, r + 100);
    out.set_attr("/", "generation", 2);
    out.flush();
    throw std::runtime_error("simulated failure");
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "simulated failure");
  }
  EXPECT_FALSE(fs::exists(path + ".partial"));
  EXPECT_EQ(slurp(path), before);
  EXPECT_EQ(fs::last_write_time(path), mtime);
  EXPECT_EQ(H5Reader(path).get_attr_int("/", "generation"), 1);

  // 3. moved-from / move-assigned outputs abandon correctly too
  {
    H5Output a = H5Output::create(path);
    H5Output b = std::move(a);
    EXPECT_TRUE(b.is_open());
    b = H5Output::create(file("other.h5"));  // abandons the first
    EXPECT_FALSE(fs::exists(path + ".partial"));
    b.commit(true);
  }
  EXPECT_TRUE(fs::exists(file("other.h5")));
  EXPECT_EQ(slurp(path), before);
}

TEST_F(H5Test, KilledRunKeepsFlushedRows) {
  const std::string path = file("killed.h5");
  {  // an older complete result exists at the final path
    H5Output out = H5Output::create(path);
    out.set_attr("/", "generation", 1);
    out.commit(true);
  }
  const std::string before = slurp(path);

  // 5000 rows flushed, then 3000 more buffered rows, then SIGKILL.
  run_killed_child([&] {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/eval", kAllCols);
    out.set_attr("/", "generation", 2);
    for (int r = 0; r < 5000; ++r) put_row(t, r);
    out.flush();
    for (int r = 5000; r < 8000; ++r) put_row(t, r);
    t.put(0, 1.0);  // and a half-written row
    die();
  });
  EXPECT_EQ(slurp(path), before);
  ASSERT_TRUE(fs::exists(path + ".partial"));
  {
    H5Reader rd(path + ".partial");
    EXPECT_EQ(rd.get_attr_int("/", "complete"), 0);
    EXPECT_EQ(rd.get_attr_int("/", "generation"), 2);
    for (const auto& c : kAllCols) EXPECT_EQ(rd.rows("/eval/" + c.name), 5000) << c.name;
    check_rows(rd, "/eval", 0, 5000);
  }
  if (have_h5py()) {  // h5py opens the killed file too
    const std::string cmd = "/usr/bin/python3 -c \"import h5py, sys; f = h5py.File(sys.argv[1], 'r'); "
                            "assert f['eval/pos'].shape == (5000, 3); assert f.attrs['complete'] == 0\" " +
                            path + ".partial";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }

  // Automatic block writes are durable too: 10000 rows with a flush at 5000 -> the file holds
  // rows up to the last block boundary (8192) even without another flush().
  run_killed_child([&] {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/eval", kAllCols);
    for (int r = 0; r < 10000; ++r) {
      put_row(t, r);
      if (r == 4999) out.flush();
    }
    die();
  });
  {
    H5Reader rd(path + ".partial");
    const std::int64_t block = 4096;
    for (const auto& c : kAllCols) EXPECT_EQ(rd.rows("/eval/" + c.name), 2 * block) << c.name;
    check_rows(rd, "/eval", 0, 2 * block);
  }
  EXPECT_EQ(slurp(path), before);

  // The .partial of a killed run can be resumed with open_append.
  {
    H5Output out = H5Output::open_append(path + ".partial");
    Table& t = out.table("/eval", kAllCols);
    EXPECT_EQ(t.rows(), 8192);
    for (int r = 8192; r < 10000; ++r) put_row(t, r);
    out.commit(true);
  }
  H5Reader rd(path + ".partial");
  EXPECT_EQ(rd.get_attr_int("/", "complete"), 1);
  check_rows(rd, "/eval", 0, 10000);
}

TEST_F(H5Test, KilledAppendKeepsFlushedRows) {
  const std::string path = file("log.h5");
  {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/train", kAllCols);
    for (int r = 0; r < 300; ++r) put_row(t, r);
    out.commit(false);
  }
  run_killed_child([&] {
    H5Output out = H5Output::open_append(path);
    Table& t = out.table("/train", kAllCols);
    for (int r = 300; r < 700; ++r) put_row(t, r);
    t.flush();
    for (int r = 700; r < 800; ++r) put_row(t, r);  // lost
    die();
  });
  H5Reader rd(path);
  EXPECT_EQ(rd.get_attr_int("/", "complete"), 0);
  EXPECT_EQ(rd.rows("/train/t"), 700);
  check_rows(rd, "/train", 0, 700);
}

TEST_F(H5Test, SnapshotIsAConsistentCopy) {
  const std::string path = file("log.h5"), snap = file("snap.h5");
  std::vector<Column> cols = {{"x", DType::f64}, {"v", DType::i32, 3}};
  auto row = [](Table& t, int r) {
    t.put(0, 0.5 * r);
    t.put(1, std::array<std::int32_t, 3>{r, -r, 2 * r});
    t.end_row();
  };
  {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/log", cols);
    for (int r = 0; r < 5000; ++r) row(t, r);
    out.set_attr("/", "checkpoint_rows", 5000);
    out.snapshot(snap);
    EXPECT_FALSE(fs::exists(snap + ".partial"));
    for (int r = 5000; r < 6000; ++r) row(t, r);
    {  // readable while the writer keeps the original open
      H5Reader rd(snap);
      EXPECT_EQ(rd.rows("/log/x"), 5000);
      EXPECT_EQ(rd.get_attr_int("/", "complete"), 0);
      EXPECT_EQ(rd.get_attr_int("/", "checkpoint_rows"), 5000);
      auto v = rd.read_i64_2d("/log/v");
      EXPECT_EQ(v(4999, 2), 2 * 4999);
    }
    EXPECT_THROW(out.snapshot(path + ".partial"), IoError);
    EXPECT_THROW(out.snapshot(file("no/dir/s.h5")), IoError);
    out.commit(true);
  }
  // A resumed run can continue from the snapshot.
  {
    H5Output out = H5Output::open_append(snap);
    Table& t = out.table("/log", cols);
    EXPECT_EQ(t.rows(), 5000);
    for (int r = 5000; r < 6000; ++r) row(t, r);
    out.commit(true);
  }
  H5Reader a(path), b(snap);
  EXPECT_EQ(a.read_f64("/log/x"), b.read_f64("/log/x"));
  EXPECT_EQ(a.read_i64_2d("/log/v").data, b.read_i64_2d("/log/v").data);
}

// A log whose last chunk no longer decodes (what a kill inside flush() can leave) is refused by
// open_append().table() with a message, instead of resuming on broken data.
TEST_F(H5Test, DamagedTailIsDetectedOnResume) {
  const std::string path = file("dmg.h5");
  {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/log", kAllCols);
    for (int r = 0; r < 5000; ++r) put_row(t, r);
    out.commit(false);
  }
  // Overwrite the compressed bytes of the last chunk of /log/t.
  haddr_t addr = 0;
  hsize_t size = 0;
  {
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = H5Dopen2(f, "/log/t", H5P_DEFAULT);
    hsize_t off[1] = {4096};
    unsigned mask = 0;
    ASSERT_GE(H5Dget_chunk_info_by_coord(d, off, &mask, &addr, &size), 0);
    H5Dclose(d);
    H5Fclose(f);
  }
  ASSERT_GT(size, 0u);
  {
    std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary);
    io.seekp(static_cast<std::streamoff>(addr));
    std::string junk(size, '\x5a');
    io.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  H5Output out = H5Output::open_append(path);
  std::string e = error_of([&] { out.table("/log", kAllCols); });
  EXPECT_NE(e.find("/log/t is damaged"), std::string::npos) << e;
  EXPECT_NE(e.find("4096..4999"), std::string::npos) << e;
}
