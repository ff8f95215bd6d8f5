// frustra-robustness: K degenerate scenes (scene_generator.h) traced under
// each kernel, each run in a child process so that a crash or a hang is
// counted, not fatal. Prints, per kernel, how many scenes broke an invariant
// and the median light-pass time per scene; exits non-zero if any scene broke
// under the filtered or the exact kernel (the double kernel is expected to).
//
// Invariants, per scene:
//   crash      the child died on a signal, threw, or ran past --timeout
//   nan        a NaN or infinity in the ledger or in a footprint
//   partition  a split whose parts' measures miss the beam's by more than
//              kPartitionTolerance (relative)
//   overlap    a split two of whose parts share more than kOverlapTolerance of
//              the beam (relative)
//   ledger     emitted != deposited + escaped + ... beyond kLedgerTolerance
//   referee    the exact referee (exact_partition_defect) finds two parts of
//              a split overlapping or a part outside its beam (--referee)
// The checks run inside the split observer and their time is not counted.
//
// With --scene FILE (repeatable), the files given are audited instead, each
// under each kernel: a user's asset that renders oddly or crashes, checked
// split by split.
#include "frustra/gltf_loader.h"
#include "scene_generator.h"
#include "splitter.h"
#include "frustra/tracer.h"

#include <CLI/CLI.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace frustra;

// A split's parts are built from rounded vertices; on a sliver beam of width w
// at distance |x| their measures carry relative rounding of about 1e-16 |x| / w,
// far below this. A wrong decision loses or doubles whole pieces.
constexpr double kPartitionTolerance = 1e-6;
constexpr double kOverlapTolerance = 1e-9;
constexpr double kLedgerTolerance = 1e-9;

enum Defect : unsigned { kCrash = 1, kNaN = 2, kPartition = 4, kOverlap = 8, kLedger = 16, kReferee = 32 };
constexpr const char* kDefectNames[] = {"crash", "nan", "partition", "overlap", "ledger", "referee"};
constexpr int kDefects = int(std::size(kDefectNames));

struct Outcome {
  unsigned defects = 0;
  double seconds = 0.0;  // light pass, checks excluded
  double worst_partition = 0.0, worst_overlap = 0.0, imbalance = 0.0;
  std::uint64_t splits = 0, refereed = 0;
};

// What to trace: a generated scene (JSON in memory, radiometric units) or a
// user's file (loaded as frustra-render loads it).
struct Subject {
  std::string gltf;  // the generated scene's text, or empty
  std::string path;  // the file, or empty
};

// Runs in the child.
Outcome trace_and_check(const Subject& subject, Kernel kernel, int max_depth, bool referee) {
  Outcome out;
  const Scene scene = subject.path.empty()
                          ? load_gltf_from_memory(subject.gltf, "generated", ".", {LightUnits::Radiometric})
                          : load_gltf(subject.path);
  TraceOptions options;
  options.threads = 1;
  options.max_depth = max_depth;
  options.kernel = kernel;
  double checking = 0.0;
  options.on_split = [&](const SplitEvent& event) {
    // Finer beams landed on another's split (SplitEvent::was_split) are not
    // split: booked on that split's triangles in their cones, within the
    // tolerance of a partition.
    if (!event.was_split && !event.candidates.empty()) return;
    const Beam& beam = event.beam;
    const SplitResult& split = event.split;
    const auto start = std::chrono::steady_clock::now();
    const double p = partition_error(split, beam), o = max_overlap(split, beam);
    out.worst_partition = std::max(out.worst_partition, std::isfinite(p) ? p : 1e300);
    out.worst_overlap = std::max(out.worst_overlap, std::isfinite(o) ? o : 1e300);
    for (const Fragment& f : split.fragments)
      for (const Vec3& v : f.polygon.v)
        if (!std::isfinite(v.x + v.y + v.z)) out.defects |= kNaN;
    ++out.splits;
    if (referee) {
      ++out.refereed;
      if (const auto defect = exact_partition_defect(scene.triangles, event.candidates, beam)) {
        if (!(out.defects & kReferee))
          std::fprintf(stderr, "robustness: beam %s: %s\n", beam.id.c_str(), defect->c_str());
        out.defects |= kReferee;
      }
    }
    checking += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const LightTransport t = trace_lights(scene, options);
  out.seconds = std::max(0.0, t.stats.seconds - checking);
  const LedgerEntry e = t.ledger.total();
  for (const Spectrum& s :
       {e.emitted, e.deposited, e.escaped, e.absorbed, e.scattered, e.culled, e.truncated, e.shading_gain})
    if (!finite(s)) out.defects |= kNaN;
  for (const Footprint& f : t.footprints)
    if (!finite(f.intensity)) out.defects |= kNaN;
  out.imbalance = e.rel_imbalance();
  if (!(out.imbalance <= kLedgerTolerance)) out.defects |= kLedger;
  if (!(out.worst_partition <= kPartitionTolerance)) out.defects |= kPartition;
  if (!(out.worst_overlap <= kOverlapTolerance)) out.defects |= kOverlap;
  return out;
}

// Forks a child for one run; a signal, an exception or the timeout is a crash.
Outcome run_isolated(const Subject& subject, Kernel kernel, int max_depth, bool referee, double timeout) {
  int fd[2];
  if (pipe(fd) != 0) return {kCrash};
  const pid_t pid = fork();
  if (pid < 0) return {kCrash};
  if (pid == 0) {
    close(fd[0]);
    Outcome o{kCrash};
    try {
      o = trace_and_check(subject, kernel, max_depth, referee);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "robustness: %s\n", e.what());
    }
    const ssize_t n = write(fd[1], &o, sizeof o);
    _exit(n == ssize_t(sizeof o) ? 0 : 1);
  }
  close(fd[1]);
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      close(fd[0]);
      return {kCrash, timeout};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  Outcome o{kCrash};
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && read(fd[0], &o, sizeof o) == ssize_t(sizeof o);
  close(fd[0]);
  if (!ok) o = {kCrash};
  return o;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"frustra-robustness: degenerate scenes (or the files given) under each kernel; a table of "
               "broken invariants and times"};
  int scenes = 200, max_depth = 12;
  double timeout = 120.0;
  std::uint64_t first_seed = 1;
  std::vector<std::string> kernel_names{"double", "filtered", "exact"}, files;
  bool verbose = false, referee = false;
  cli.add_option("-k,--scenes", scenes, "number of scenes (kinds in turn: soup, tiles, mirrors, glass, scales, smooth)")
      ->check(CLI::Range(1, 1000000))->capture_default_str();
  cli.add_option("--seed", first_seed, "seed of the first scene")->capture_default_str();
  cli.add_option("--scene", files, "audit this glTF file instead of generated scenes (repeatable)")
      ->check(CLI::ExistingFile);
  cli.add_option("--kernels", kernel_names, "kernels to compare")
      ->check(CLI::IsMember({"double", "filtered", "exact"}))->delimiter(',')->capture_default_str();
  cli.add_option("--max-depth", max_depth, "bounces per beam (mirror boxes loop)")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  cli.add_option("--timeout", timeout, "seconds a scene may take before it counts as a hang")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cli.add_flag("--referee", referee, "also re-split every beam with exact constructions and check exactly that "
                                     "its parts tile it (slow: CGAL's exact kernel on every split)");
  cli.add_flag("-v,--verbose", verbose, "list every broken scene");
  CLI11_PARSE(cli, argc, argv);

  std::vector<Kernel> kernels;
  for (const std::string& k : kernel_names) kernels.push_back(*parse_kernel(k));
  struct Column {
    int broken = 0, by_defect[kDefects] = {};
    std::vector<double> seconds;
  };
  std::vector<Column> columns(kernels.size());
  const int subjects = files.empty() ? scenes : int(files.size());
  for (int s = 0; s < subjects; ++s) {
    Subject subject;
    std::string name;
    if (files.empty()) {
      const DegenerateKind kind = kAllDegenerateKinds[s % std::size(kAllDegenerateKinds)];
      const std::uint64_t seed = first_seed + std::uint64_t(s / std::size(kAllDegenerateKinds));
      SeededChoices choices(seed);
      subject.gltf = generate_degenerate_gltf(kind, choices);
      name = std::string("frustra-fuzzgen --kind ") + to_string(kind) + " --seed " + std::to_string(seed);
    } else {
      subject.path = name = files[std::size_t(s)];
    }
    for (std::size_t k = 0; k < kernels.size(); ++k) {
      const Outcome o = run_isolated(subject, kernels[k], max_depth, referee, timeout);
      Column& c = columns[k];
      c.seconds.push_back(o.seconds);
      std::string what;
      for (int d = 0; d < kDefects; ++d)
        if (o.defects & (1u << d)) {
          ++c.by_defect[d];
          what += std::string(what.empty() ? "" : ", ") + kDefectNames[d];
        }
      if (o.defects) ++c.broken;
      if (!files.empty())
        std::printf("%s, %s kernel: %s; %llu splits (%llu refereed), partition %.1e, overlap %.1e, ledger %.1e, "
                    "light pass %.2f s\n",
                    name.c_str(), to_string(kernels[k]), o.defects ? what.c_str() : "holds",
                    (unsigned long long)o.splits, (unsigned long long)o.refereed, o.worst_partition,
                    o.worst_overlap, o.imbalance, o.seconds);
      else if (o.defects && verbose)
        std::fprintf(stderr, "  %s: %s: %s (partition %.1e, overlap %.1e, ledger %.1e)\n", to_string(kernels[k]),
                     name.c_str(), what.c_str(), o.worst_partition, o.worst_overlap, o.imbalance);
    }
    if (files.empty()) std::fprintf(stderr, "\rrobustness: %d/%d scenes", s + 1, scenes);
  }
  bool failed = false;
  for (std::size_t k = 0; k < kernels.size(); ++k)
    if (kernels[k] != Kernel::Double && columns[k].broken > 0) failed = true;
  if (!files.empty()) return failed ? 1 : 0;
  std::fprintf(stderr, "\n");

  const double reference = median(columns[0].seconds);
  std::printf("%d degenerate scenes (seeds %llu.., kinds in turn), max depth %d, one thread%s\n\n", scenes,
              (unsigned long long)first_seed, max_depth, referee ? ", every split refereed" : "");
  std::printf("| kernel | broken scenes | crash | nan | partition | overlap | ledger | referee | median light pass (ms) "
              "| vs %s |\n",
              to_string(kernels[0]));
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (std::size_t k = 0; k < kernels.size(); ++k) {
    const Column& c = columns[k];
    const double m = median(c.seconds);
    std::printf("| %s | %d | %d | %d | %d | %d | %d | %d | %.2f | %.2fx |\n", to_string(kernels[k]), c.broken,
                c.by_defect[0], c.by_defect[1], c.by_defect[2], c.by_defect[3], c.by_defect[4], c.by_defect[5],
                1e3 * m, reference > 0.0 ? m / reference : 0.0);
  }
  return failed ? 1 : 0;
}
