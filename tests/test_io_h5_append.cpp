// lib/io HDF5 append: truncate and resume, and a replay after truncate is bit-identical.
#include "h5_test_util.hpp"

using namespace h5test;

TEST_F(H5Test, AppendTruncateResume) {
  const std::string path = file("train.h5");
  const std::vector<Column> cols = {{"step", DType::i64}, {"loss", DType::f64},
                                    {"act", DType::f32, 2}};
  auto old_loss = [](int r) { return 1.0 / (r + 1); };
  auto new_loss = [](int r) { return -1.0 * r; };
  {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/log", cols);
    for (int r = 0; r < 100; ++r) {
      t.put(0, r);
      t.put(1, old_loss(r));
      t.put(2, std::array<float, 2>{float(r), float(-r)});
      t.end_row();
    }
    out.set_attr("/", "checkpoint", "ckpt_60");
    out.set_attr("/", "checkpoint_rows", 60);
    out.commit(false);
  }
  {
    H5Output out = H5Output::open_append(path);
    EXPECT_EQ(out.get_attr_int("/", "complete"), 0);
    EXPECT_EQ(out.get_attr_string("/", "checkpoint"), "ckpt_60");
    const std::int64_t keep = out.get_attr_int("/", "checkpoint_rows");
    Table& t = out.table("/log", cols);
    EXPECT_EQ(t.rows(), 100);
    t.truncate(keep);
    EXPECT_EQ(t.rows(), 60);
    for (int r = 60; r < 100; ++r) {
      t.put(t.col("step"), r);
      t.put(t.col("loss"), new_loss(r));
      float a[2] = {0.5f, float(r)};
      t.put(t.col("act"), a, 2);
      t.end_row();
    }
    out.close();
    EXPECT_THROW(out.close(), IoError);
  }
  {
    H5Reader rd(path);
    auto step = rd.read_i64("/log/step");
    auto loss = rd.read_f64("/log/loss");
    auto act = rd.read_f64_2d("/log/act");
    ASSERT_EQ(step.size(), 100u);
    ASSERT_EQ(act.rows, 100);
    for (int r = 0; r < 100; ++r) {
      EXPECT_EQ(step[r], r);
      EXPECT_TRUE(same_bits(loss[r], r < 60 ? old_loss(r) : new_loss(r))) << r;
      EXPECT_EQ(act(r, 0), r < 60 ? float(r) : 0.5f) << r;
      EXPECT_EQ(act(r, 1), r < 60 ? float(-r) : float(r)) << r;
    }
  }
  // Mismatching columns on reopen are refused with a useful message.
  {
    H5Output out = H5Output::open_append(path);
    std::string e = error_of([&] { out.table("/log", {{"step", DType::i64}, {"loss", DType::f64}}); });
    EXPECT_NE(e.find("act"), std::string::npos) << e;
    e = error_of([&] {
      out.table("/log", {{"step", DType::i32}, {"loss", DType::f64}, {"act", DType::f32, 2}});
    });
    EXPECT_NE(e.find("step"), std::string::npos) << e;
    EXPECT_NE(e.find("int32"), std::string::npos) << e;
    e = error_of([&] {
      out.table("/log", {{"step", DType::i64}, {"loss", DType::f64}, {"act", DType::f32, 3}});
    });
    EXPECT_NE(e.find("width"), std::string::npos) << e;
    out.commit(true);
  }
  EXPECT_EQ(H5Reader(path).get_attr_int("/", "complete"), 1);
}

// Truncating across chunk boundaries and replaying gives bit-identical data.
TEST_F(H5Test, TruncateAndReplayIsBitIdentical) {
  const std::string path = file("replay.h5");
  const std::int64_t n = 10007, keep = 4100;
  {
    H5Output out = H5Output::create(path);
    Table& t = out.table("/eval", kAllCols);
    for (std::int64_t r = 0; r < n; ++r) put_row(t, r + 1000000);  // garbage to be replaced
    out.commit(false);
  }
  {
    H5Output out = H5Output::open_append(path);
    Table& t = out.table("/eval", kAllCols);
    ASSERT_EQ(t.rows(), n);
    t.truncate(0);
    for (std::int64_t r = 0; r < keep; ++r) put_row(t, r);
    // truncate inside the buffered region, then at a persisted row
    t.truncate(keep - 3);
    for (std::int64_t r = keep - 3; r < keep + 50; ++r) put_row(t, r);
    t.flush();
    t.truncate(keep);
    EXPECT_EQ(t.rows(), keep);
    for (std::int64_t r = keep; r < n; ++r) put_row(t, r);
    out.commit(true);
  }
  std::string a = slurp(path);
  {
    H5Reader rd(path);
    for (const auto& c : kAllCols) EXPECT_EQ(rd.rows("/eval/" + c.name), n);
    check_rows(rd, "/eval", 0, n);
  }
  // Same data written in one go reads back equal.
  const std::string ref = file("ref.h5");
  {
    H5Output out = H5Output::create(ref);
    Table& t = out.table("/eval", kAllCols);
    for (std::int64_t r = 0; r < n; ++r) put_row(t, r);
    out.commit(true);
  }
  H5Reader r1(path), r2(ref);
  for (const auto& c : kAllCols) {
    auto x = r1.read_f64_2d("/eval/" + c.name), y = r2.read_f64_2d("/eval/" + c.name);
    ASSERT_EQ(x.data.size(), y.data.size());
    EXPECT_EQ(std::memcmp(x.data.data(), y.data.data(), x.data.size() * sizeof(double)), 0) << c.name;
  }
}
