// One schema per row drives the journal and the results file: rows written and
// read back through both are the rows that went in, the file describes its own
// columns, and an inconsistent file is refused rather than misread.
#include <gtest/gtest.h>

#include <H5Cpp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/errors.hpp"
#include "io/store/result_rows.hpp"
#include "io/store/table_io.hpp"

#include "support/cli_run.hpp"

namespace attain::store {
namespace {

std::string temp_path(const std::string& name) { return attain::test::temp_path("attain_schema", name); }

const SweepDims kDims{2, 1, 8};

std::vector<TauResult> sample_tau_rows() {
  TauResult ok;
  ok.id = 3;
  ok.round = 1;
  ok.tau = 1.25;
  ok.intervals = 8;
  ok.J = 1e-12;
  ok.phi = std::sqrt(2e-12);
  ok.reached = true;
  ok.status = TaskStatus::finished(StopReason::kCostFloor);
  ok.best_start = "warm:tau=1.5";
  ok.iterations = 7;
  ok.evaluations = 19;
  ok.u = {1, -1, 1, 1, -1, -1, 0.5, 1};
  ok.final_state = {1e-7, -2e-7};
  ok.wall_seconds = 0.25;
  ok.cpu_seconds = 0.24;
  // Three entries of two solves (TaskTrace's seven fields each).
  ok.trace.values = {0, 0, 2.0, 0.1, 0.0, 1, 1e-5, 0, 1, 1.0, 0.01, 0.5, 3, 2e-5, 1, 0, 1e-12, 1e-9, 0.0, 4, 3e-5};
  TauResult coarse = ok;  // a grid task at N = 4: stored resampled to 8, read back at 4
  coarse.id = 0;
  coarse.round = 0;
  coarse.intervals = 4;
  coarse.u = {1, -1, 0.25, 1};
  coarse.status = TaskStatus::finished(StopReason::kIterationLimit);
  coarse.trace.values.resize(2 * 7);
  TauResult failed;
  failed.id = 1;
  failed.tau = 9.0;
  failed.intervals = 8;
  failed.status = TaskStatus::failure("zero: CVODES too much work; bang_up_down: " + std::string(600, 'x'));
  return {coarse, failed, ok};
}

void expect_same(const TauResult& a, const TauResult& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.round, b.round);
  EXPECT_EQ(a.tau, b.tau);
  EXPECT_EQ(a.intervals, b.intervals);
  EXPECT_TRUE(a.J == b.J || (std::isnan(a.J) && std::isnan(b.J)));
  EXPECT_EQ(a.reached, b.reached);
  EXPECT_EQ(a.status.kind, b.status.kind);
  EXPECT_EQ(a.status.reason, b.status.reason);
  EXPECT_EQ(a.status.text(), b.status.text());
  EXPECT_EQ(a.best_start, b.best_start);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.final_state, b.final_state);
  EXPECT_EQ(a.wall_seconds, b.wall_seconds);
  EXPECT_EQ(a.trace.parameters, b.trace.parameters);
  EXPECT_EQ(a.trace.values, b.trace.values);
}

TEST(RowSchema, SweepRowsRoundTripThroughTheJournal) {
  const std::string path = temp_path("sweep.h5.partial");
  const auto rows = sample_tau_rows();
  const JournalHeader h = sweep_journal_header("spec text", "double_integrator", "grid", "lm", kDims);
  {
    SweepJournal j(path, h, tau_result_schema(kDims), {rows[0]});  // one carried over by a resume
    j.append(rows[1]);
    j.append(rows[2]);
    j.close();
  }
  const SweepJournal::Contents c = read_sweep_journal(path);
  EXPECT_EQ(c.header.spec_text, "spec text");
  EXPECT_EQ(c.header.settings, h.settings);
  EXPECT_EQ(c.header.size("full_intervals"), 8);
  ASSERT_EQ(c.rows.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) expect_same(c.rows[i], rows[i]);
  EXPECT_TRUE(c.rows[1].u.empty());  // a failed row has no control
  std::filesystem::remove(path);
}

TEST(RowSchema, SweepRowsRoundTripThroughTheResultsFileWithTheirTable) {
  const std::string path = temp_path("sweep.h5");
  const auto rows = sample_tau_rows();
  const Schema<TauResult> schema = tau_result_schema(kDims);
  {
    H5::H5File f(path, H5F_ACC_TRUNC);
    H5::Group g = f.createGroup("/sweep");
    write_table(g, schema, rows);
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  const H5::Group g = f.openGroup("/sweep");
  const std::vector<TauResult> back = read_table(g, schema);
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) expect_same(back[i], rows[i]);
  // The file describes its columns: the schema's, in order, with types and widths.
  const std::vector<ColumnEntry> entries = read_column_entries(g);
  ASSERT_EQ(entries.size(), schema.size());
  for (std::size_t c = 0; c < schema.size(); ++c) {
    EXPECT_EQ(entries[c].name, schema[c].name);
    EXPECT_EQ(entries[c].type, to_string(schema[c].type));
    EXPECT_EQ(entries[c].width, static_cast<long long>(schema[c].width()));
    EXPECT_FALSE(entries[c].description.empty()) << schema[c].name;
  }
  EXPECT_EQ(h5::read_ints(g, "failed"), (std::vector<int>{0, 1, 0}));
  EXPECT_EQ(h5::read_ints(g, "stop_reason"), (std::vector<int>{3, 6, 2}));
  std::filesystem::remove(path);
}

// An array column can be empty in every row: a policy's switches_<control> when no grid
// point switches. Its chunking once divided by its width (SIGFPE).
TEST(RowSchema, AnArrayColumnOfWidthZeroRoundTripsThroughTheResultsFile) {
  struct Row {
    int id = 0;
    std::vector<double> pair = {0, 0};
  };
  const Schema<Row> schema = {
      int_column<Row>(
          "id", "", [](const Row& r) { return r.id; }, [](Row& r, int v) { r.id = v; }),
      array_column<Row>(
          "none", "no values in any row", {0}, [](const Row&, double*) {}, [](Row&, const double*) {}),
      array_column<Row>(
          "pair", "", {2}, [](const Row& r, double* out) { std::copy_n(r.pair.begin(), 2, out); },
          [](Row& r, const double* in) { r.pair.assign(in, in + 2); })};
  std::vector<Row> rows(3);
  for (int i = 0; i < 3; ++i) rows[i] = Row{i, {0.5 * i, -1.0 * i}};
  const std::string path = temp_path("zero_width.h5");
  {
    H5::H5File f(path, H5F_ACC_TRUNC);
    H5::Group g = f.createGroup("/t");
    write_table(g, schema, rows);
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  const std::vector<Row> back = read_table(f.openGroup("/t"), schema);
  ASSERT_EQ(back.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].id, i);
    EXPECT_EQ(back[i].pair, rows[i].pair);
  }
  f.close();
  std::filesystem::remove(path);
}

TEST(RowSchema, AResultsFileWithColumnsOfDifferentLengthsIsRefused) {
  const std::string path = temp_path("bad.h5");
  const Schema<TauResult> schema = tau_result_schema(kDims);
  {
    H5::H5File f(path, H5F_ACC_TRUNC);
    H5::Group g = f.createGroup("/sweep");
    auto rows = sample_tau_rows();
    write_table(g, schema, rows);
    g.unlink("phi");
    h5::write(g, "phi", std::vector<double>{0.1, 0.2}, {2});  // one row short
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  try {
    (void)read_table(f.openGroup("/sweep"), schema);
    FAIL() << "read a file whose columns disagree";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'phi' has 2 rows"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(RowSchema, AJournalWhoseTraceItemsWereCutShortKeepsTheRowsBeforeTheCut) {
  const std::string path = temp_path("cut.h5.partial");
  const auto rows = sample_tau_rows();  // traces of 2, 0 and 3 entries
  {
    SweepJournal j(path, sweep_journal_header("s", "double_integrator", "grid", "lm", kDims), tau_result_schema(kDims),
                   {});
    for (const TauResult& r : rows) j.append(r);
    j.close();
  }
  {
    // The items of the last row lost (a file cut before they reached the disk).
    H5::H5File f(path, H5F_ACC_RDWR);
    H5::DataSet ds = f.openDataSet("trace");
    const hsize_t dims[2] = {3, 7};
    ds.extend(dims);
  }
  const SweepJournal::Contents c = read_sweep_journal(path);
  ASSERT_EQ(c.rows.size(), 2u) << "the row whose trace is incomplete is dropped, and is solved again";
  expect_same(c.rows[0], rows[0]);
  expect_same(c.rows[1], rows[1]);
  std::filesystem::remove(path);
}

// A column that cannot be opened at all (kill -9 once caught a dataset's object
// header mid-update; here its link is gone): no row can be told complete, so all
// are solved again, and the resume goes on instead of refusing the journal.
TEST(RowSchema, AJournalWithAColumnThatCannotBeOpenedHasEveryRowSolvedAgain) {
  const std::string path = temp_path("unopenable.h5.partial");
  for (const char* dataset : {"trace_count", "trace", "task_id"}) {
    SCOPED_TRACE(dataset);
    {
      SweepJournal j(path, sweep_journal_header("s", "double_integrator", "grid", "lm", kDims),
                     tau_result_schema(kDims), {});
      for (const TauResult& r : sample_tau_rows()) j.append(r);
      j.close();
    }
    {
      H5::H5File f(path, H5F_ACC_RDWR);
      H5Ldelete(f.getId(), dataset, H5P_DEFAULT);
    }
    const SweepJournal::Contents c = read_sweep_journal(path);
    EXPECT_TRUE(c.rows.empty());
    EXPECT_EQ(c.unopenable_dataset, dataset);
    EXPECT_EQ(c.damaged_rows, std::string(dataset) == "task_id" ? 0u : 3u);  // task_id lists the rows
    std::filesystem::remove(path);
  }
}

TEST(RowSchema, AResultsFileWhoseTraceOffsetsDisagreeIsRefused) {
  const std::string path = temp_path("bad_offsets.h5");
  const Schema<TauResult> schema = tau_result_schema(kDims);
  {
    H5::H5File f(path, H5F_ACC_TRUNC);
    H5::Group g = f.createGroup("/sweep");
    write_table(g, schema, sample_tau_rows());
    g.unlink("trace_offsets");
    h5::write(g, "trace_offsets", std::vector<long long>{0, 2, 2, 9}, {4});  // beyond the 5 entries
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  try {
    (void)read_table(f.openGroup("/sweep"), schema);
    FAIL() << "read a trace past its end";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'trace_offsets' does not span 'trace'"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(RowSchema, StartRowsRoundTripThroughTheJournal) {
  const std::string path = temp_path("identify.h5.partial");
  StartResult ok;
  ok.id = 4;
  ok.alpha0 = {1.0, 2.0};
  ok.alpha = {1.5, 2.5};
  ok.cost = 3e-20;
  ok.status = TaskStatus::finished(StopReason::kCostChange);
  ok.iterations = 12;
  ok.evaluations = 30;
  ok.trace.parameters = 2;  // and the two parameters per entry
  ok.trace.values = {0, 0, 5.0, 1.0, 0.0, 1, 1e-4, 1.0, 2.0, 0, 1, 3e-20, 1e-12, 0.7, 2, 2e-4, 1.5, 2.5};
  StartResult failed;
  failed.id = 2;
  failed.alpha0 = {0.5, 0.25};
  failed.status = TaskStatus::failure("outside the model's domain");
  {
    IdentifyJournal j(path, identify_journal_header("s", "budworm", "lm", 2), start_result_schema(2), {});
    j.append(ok);
    j.append(failed);
    j.close();
  }
  const IdentifyJournal::Contents c = read_identify_journal(path);
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0].alpha, ok.alpha);
  EXPECT_EQ(c.rows[0].trace.values, ok.trace.values);
  EXPECT_EQ(c.rows[0].trace.parameters, 2);
  EXPECT_TRUE(c.rows[1].trace.empty());
  EXPECT_EQ(c.rows[0].status.kind, TaskKind::kOk);
  EXPECT_EQ(c.rows[1].status.message, "outside the model's domain");
  EXPECT_TRUE(c.rows[1].alpha.empty());  // failed before it had an estimate
  EXPECT_EQ(c.rows[1].alpha0, failed.alpha0);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace attain::store
