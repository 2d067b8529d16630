// The headline runs against committed answer files, in the manner of SUNDIALS'
// example outputs: tests/answers/NAME.out lists each number the run must give,
// with the tolerance it is held to and why. A change of the engine that moves one
// of them fails here and must be explained (and the file regenerated with
// ATTAIN_UPDATE_ANSWERS=1, which keeps the tolerances and rewrites the values).
#include <gtest/gtest.h>

#include <H5Cpp.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/validate.hpp"
#include "io/store/h5.hpp"
#include "io/store/kinds/parameter_sweep.hpp"
#include "io/store/result_rows.hpp"
#include "io/store/table_io.hpp"

namespace attain {
namespace {

using Values = std::vector<std::pair<std::string, double>>;

double attr_double(const H5::H5Object& o, const std::string& name) {
  double v = std::nan("");
  o.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
  return v;
}
long long attr_int(const H5::H5Object& o, const std::string& name) {
  long long v = 0;
  o.openAttribute(name).read(H5::PredType::NATIVE_LLONG, &v);
  return v;
}

Values sweep_values(const std::string& path) {
  H5::H5File f(path, H5F_ACC_RDONLY);
  const H5::Group s = f.openGroup("/sweep");
  const int n = static_cast<int>(f.openGroup("/").openAttribute("state_names").getSpace().getSimpleExtentNpoints());
  const int m = static_cast<int>(f.openGroup("/").openAttribute("control_names").getSpace().getSimpleExtentNpoints());
  const auto rows =
      store::read_table(s, store::tau_result_schema({n, m, static_cast<int>(attr_int(s, "full_intervals"))}));
  Values v{{"reached", static_cast<double>(attr_int(s, "reached"))},
           {"tau_star", attr_double(s, "tau_star")},
           {"bracket_lo", attr_double(s, "bracket_lo")},
           {"phi_min", attr_double(s, "phi_min")},
           {"tasks", static_cast<double>(rows.size())}};
  double failed = 0, iterations = 0, evaluations = 0, rounds = 0;
  for (const TauResult& r : rows) {
    failed += r.status.failed();
    iterations += r.iterations;
    evaluations += r.evaluations;
    rounds = std::max(rounds, static_cast<double>(r.round + 1));
  }
  v.insert(v.end(),
           {{"failed_tasks", failed}, {"rounds", rounds}, {"iterations", iterations}, {"evaluations", evaluations}});
  const H5::Group st = s.openGroup("optimal/switching_times");
  for (hsize_t k = 0; k < st.getNumObjs(); ++k) {
    const std::string c = st.getObjnameByIdx(k);
    const std::vector<double> times = h5::read_doubles(st, c);
    v.emplace_back("switches_" + c, static_cast<double>(times.size()));
    for (std::size_t i = 0; i < times.size(); ++i)
      v.emplace_back("switch_" + c + "_" + std::to_string(i + 1), times[i]);
  }
  return v;
}

Values identify_values(const std::string& path) {
  H5::H5File f(path, H5F_ACC_RDONLY);
  const H5::Group g = f.openGroup("/identify");
  const H5::Attribute a = g.openAttribute("parameter_names");
  const auto q = static_cast<int>(a.getSpace().getSimpleExtentNpoints());
  const auto rows = store::read_table(g, store::start_result_schema(q));
  Values v{{"best_cost", attr_double(g, "best_cost")},
           {"rank", static_cast<double>(attr_int(g, "rank"))},
           {"optima", static_cast<double>(attr_int(g, "optima"))},
           {"starts_at_best", static_cast<double>(attr_int(g, "starts_at_best"))},
           {"starts", static_cast<double>(rows.size())}};
  double failed = 0, evaluations = 0;
  for (const StartResult& r : rows) failed += r.status.failed(), evaluations += r.evaluations;
  v.insert(v.end(), {{"failed_starts", failed}, {"evaluations", evaluations}});
  const long long best = attr_int(g, "best_start");
  std::vector<char*> names(q);
  a.read(H5::StrType(H5::PredType::C_S1, H5T_VARIABLE), names.data());
  // The best estimate re-solved at a tight tolerance (/identify/refined), when it was.
  std::vector<double> refined;
  if (g.nameExists("refined") && g.openGroup("refined").nameExists("estimates"))
    refined = h5::read_doubles(g.openGroup("refined"), "estimates");
  for (int j = 0; j < q; ++j) {
    v.emplace_back("estimate_" + std::string(names[j]), rows.at(best).alpha.at(j));
    if (!refined.empty()) v.emplace_back("refined_" + std::string(names[j]), refined.at(j));
    H5free_memory(names[j]);
  }
  return v;
}

// The robot over its load: the policy table's headline numbers, and a recall between grid points.
Values parameter_sweep_values(const std::string& path) {
  const store::PolicyFile pf = store::read_policy_file(path);
  const PolicyTable& t = pf.table;
  double reached = 0, tasks = 0, concave = 1;
  for (const PolicyEntry& e : t.entries) reached += e.reached, tasks += e.tasks;
  for (std::size_t k = 2; k < t.entries.size(); ++k)
    if (!(t.entries[k].tau_star - 2 * t.entries[k - 1].tau_star + t.entries[k - 2].tau_star < 0)) concave = 0;
  Values v{{"points", static_cast<double>(t.entries.size())},
           {"points_reached", reached},
           {"tasks", tasks},
           {"structure_changes", static_cast<double>(structure_changes(t).size())},
           {"tau_star_concave", concave}};
  for (double m_l : {0.0, 4.6, 10.0})
    for (const PolicyEntry& e : t.entries)
      if (e.values[0] == m_l) v.emplace_back("tau_star_m_l_" + format_number(m_l), e.tau_star);
  const RecalledPolicy r = recall_policy(t, {5.1}, {});
  v.emplace_back("recall_5.1_interpolated", r.method == RecallMethod::kInterpolated ? 1 : 0);
  v.emplace_back("recall_5.1_tau", r.tau);
  return v;
}

struct Expected {
  double value;
  std::string kind;  // exact, rel or abs
  double tolerance;
  std::string line;  // the rest of the line: why this tolerance
};

std::map<std::string, Expected> read_answers(const std::string& path, std::vector<std::string>& header) {
  std::ifstream in(path);
  std::map<std::string, Expected> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      header.push_back(line);
      continue;
    }
    std::istringstream ls(line);
    std::string key, kind;
    Expected e{};
    ls >> key >> e.value >> kind >> e.tolerance;
    e.kind = kind;
    std::getline(ls, e.line);
    out[key] = e;
  }
  return out;
}

void check_against_answers(const std::string& name, const Values& got) {
  const std::string path = std::string(ATTAIN_SOURCE_DIR) + "/tests/answers/" + name + ".out";
  std::vector<std::string> header;
  const std::map<std::string, Expected> want = read_answers(path, header);
  ASSERT_FALSE(want.empty()) << "no answers in " << path;
  if (const char* update = std::getenv("ATTAIN_UPDATE_ANSWERS"); update != nullptr && *update == '1') {
    std::ofstream out(path);
    for (const auto& h : header) out << h << '\n';
    for (const auto& [key, value] : got) {
      const auto it = want.find(key);
      const Expected e = it != want.end() ? it->second : Expected{value, "exact", 0.0, ""};
      std::ostringstream v;
      v.precision(17);
      v << value;
      out << key << ' ' << v.str() << ' ' << e.kind << ' ' << e.tolerance << e.line << '\n';
    }
    GTEST_SKIP() << "rewrote " << path;
  }
  for (const auto& [key, value] : got) {
    const auto it = want.find(key);
    if (it == want.end()) {
      ADD_FAILURE() << name << ": the run gives " << key << " = " << value << ", which " << path << " does not list";
      continue;
    }
    const Expected& e = it->second;
    const double err = std::abs(value - e.value);
    const double allowed = e.kind == "rel" ? e.tolerance * std::abs(e.value) : e.tolerance;
    EXPECT_LE(err, allowed) << name << ": " << key << " = " << value << ", the answer file says " << e.value << " ("
                            << e.kind << " " << e.tolerance << ":" << e.line << ")";
  }
  for (const auto& [key, e] : want) {
    bool found = false;
    for (const auto& [k, v] : got) found = found || k == key;
    EXPECT_TRUE(found) << name << ": " << path << " lists " << key << ", which the run no longer gives";
  }
}

std::string run_attain(const std::string& command, const std::string& spec, const std::string& out) {
  const std::string cmd = std::string(ATTAIN_BINARY) + " " + command + " " + ATTAIN_SOURCE_DIR + "/specs/" + spec +
                          " -o " + out + " --threads 2 --overwrite > " + out + ".log 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out;
}

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("attain_answers_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(Answers, CylindricalRobotSweep) {
  const std::string out = run_attain("sweep", "cylindrical_robot.toml", temp("robot.h5"));
  check_against_answers("cylindrical_robot_sweep", sweep_values(out));
  std::filesystem::remove(out);
  std::filesystem::remove(out + ".log");
}

TEST(Answers, CylindricalRobotOverItsLoad) {
  const std::string out = run_attain("sweep", "cylindrical_robot_load.toml", temp("robot_load.h5"));
  check_against_answers("cylindrical_robot_load", parameter_sweep_values(out));
  std::filesystem::remove(out);
  std::filesystem::remove(out + ".log");
}

TEST(Answers, BudwormCaseBIdentification) {
  const std::string out = run_attain("identify", "identify_budworm_B.toml", temp("budworm_B.h5"));
  check_against_answers("identify_budworm_B", identify_values(out));
  std::filesystem::remove(out);
  std::filesystem::remove(out + ".log");
}

}  // namespace
}  // namespace attain
