// Whole-process decimation: `panoprep decimate` (load, clean, decimate,
// write; the real program, run as a child process) against the time of
// loading the same OBJ, running meshopt_simplify to the same face count and
// writing the result, as a child process too (this program with --peer:
// both start, fault in their memory and exit alike; the time of the same
// work inside this process is printed beside it). One line a case: seconds of each
// (the fastest of PANOPREP_RUNS runs, 3 unless set: this VM's timings vary
// by up to 2x, mostly in the kernel's page faults), their ratio and the
// ratio of the medians, each child's own peak memory, and panoprep's stage
// times.
//   [PANOPREP_RUNS=N] build/bin/panoprep_bench_pipeline [DETAIL...]   (default: 0.527 = ~400k faces, 1.863 = ~5M)
#include <fcntl.h>
#include <meshoptimizer.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "meshprep/io/mesh_io.h"
#include "meshprep/util/memory.h"
#include "meshprep/util/timer.h"
#include "projector/scene/layout.h"
#include "samples/sample_scene.h"

namespace fs = std::filesystem;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// Load, meshopt_simplify to `target` faces, write: the peer's whole process.
double peer_pipeline(const std::string& in, const std::string& out, std::size_t target, std::size_t* faces) {
  const meshprep::Timer t;
  const meshprep::Mesh m = meshprep::read_mesh(in);
  std::vector<float> pos(m.vertex_count() * 3);
  for (std::size_t i = 0; i < m.vertex_count(); ++i)
    for (int k = 0; k < 3; ++k) pos[3 * i + k] = static_cast<float>(m.positions[i][k]);
  std::vector<unsigned> idx;
  idx.reserve(m.face_count() * 3);
  for (const auto& f : m.faces) idx.insert(idx.end(), {f.x, f.y, f.z});
  std::vector<unsigned> res(idx.size());
  float err = 0;
  res.resize(meshopt_simplify(res.data(), idx.data(), idx.size(), pos.data(), m.vertex_count(), 12, target * 3, 1.0f, 0,
                              &err));
  meshprep::Mesh o;
  o.positions = m.positions;
  for (std::size_t i = 0; i + 2 < res.size(); i += 3) {
    o.faces.emplace_back(res[i], res[i + 1], res[i + 2]);
    o.face_source.push_back(static_cast<std::uint32_t>(o.face_source.size()));
  }
  meshprep::write_mesh(o, out);
  *faces = o.face_count();
  return t.seconds();
}

/// What a child process did: wall seconds and exit status. (Its peak
/// memory it reports itself: wait4 would count the memory it shared with
/// this process at fork.)
struct ChildRun {
  double seconds = 0;
  int status = -1;
};

/// Runs argv[0] with `argv` (no shell: both programs start alike), its
/// standard output into `out_file`, and waits for it.
ChildRun run_child(const std::vector<std::string>& argv, const std::string& out_file) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const meshprep::Timer t;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) ::dup2(fd, 1), ::close(fd);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ChildRun r;
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) != pid) return r;
  r.seconds = t.seconds();
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  meshprep::use_large_pages(argv);  // the same memory settings as panoprep's: the peer loads as fast
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  if (argc == 5 && std::string(argv[1]) == "--peer") {  // the peer as a process of its own, like panoprep
    std::size_t faces = 0;
    peer_pipeline(argv[2], argv[3], std::strtoull(argv[4], nullptr, 10), &faces);
    std::printf("%zu %.1f\n", faces, meshprep::peak_memory_mb());
    return 0;
  }
  const int runs = std::max(1, std::getenv("PANOPREP_RUNS") ? std::atoi(std::getenv("PANOPREP_RUNS")) : 3);
  std::vector<double> details;
  for (int i = 1; i < argc; ++i) details.push_back(std::atof(argv[i]));
  if (details.empty()) details = {0.527, 1.863};
  const fs::path self = fs::canonical("/proc/self/exe");
  const std::string exe = (self.parent_path() / "panoprep").string();
  const fs::path dir = fs::temp_directory_path() / ("panoprep_pipeline_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const double detail : details) {
    samples::SampleOptions so;
    so.detail = detail;
    const samples::SampleScene scene = samples::build_sample_scene(so);
    const std::string obj = (dir / "scene.obj").string(), layout = (dir / "scene.json").string();
    meshprep::write_mesh(scene.mesh, obj);
    projector::write_layout(layout, scene.layout);
    const std::size_t nf = scene.mesh.face_count();
    std::printf("detail %.3f: %zu faces, OBJ %.0f MB\n", detail, nf, double(fs::file_size(obj)) / 1e6);
    for (const double ratio : {0.01, 0.002}) {
      const std::size_t target = static_cast<std::size_t>(ratio * nf);
      std::size_t peer_faces = 0;
      ChildRun peer, ours;
      peer.seconds = ours.seconds = 1e30;
      double peer_in_process = 1e30, peer_peak_mb = 0;
      nlohmann::json j;
      const std::string report = (dir / "report.json").string(), faces_file = (dir / "peer_faces.txt").string();
      const std::vector<std::string> ours_argv = {
          exe,    "decimate", obj,    "-o", (dir / "out.obj").string(), "--faces", std::to_string(target), "--layout",
          layout, "--report", report, "-q"};
      const std::vector<std::string> peer_argv = {self.string(), "--peer", obj, (dir / "peer.obj").string(),
                                                  std::to_string(target)};
      std::vector<double> peer_times, our_times;
      for (int run = 0; run < runs; ++run) {
        peer_in_process =
            std::min(peer_in_process, peer_pipeline(obj, (dir / "peer.obj").string(), target, &peer_faces));
        const ChildRun p = run_child(peer_argv, faces_file);
        double peak_mb = 0;
        if (p.status != 0 || !(std::ifstream(faces_file) >> peer_faces >> peak_mb)) {
          std::printf("  the peer process failed (%d)\n", p.status);
          return 1;
        }
        peer_times.push_back(p.seconds);
        if (p.seconds < peer.seconds) peer = p, peer_peak_mb = peak_mb;  // the fastest run's, like panoprep's report
        const ChildRun o = run_child(ours_argv, "/dev/null");
        if (o.status != 0) {
          std::printf("  panoprep decimate failed (%d)\n", o.status);
          return 1;
        }
        our_times.push_back(o.seconds);
        if (o.seconds < ours.seconds) {
          ours = o;
          std::ifstream(report) >> j;  // the stage times of the fastest run
        }
      }
      const auto& st = j["stage_seconds"];
      std::printf(
          "  %.1f %% = %zu faces: panoprep %.2f s (read %.2f, clean %.2f, decimate %.2f, write %.2f; peak %.0f MB, "
          "%zu faces) | load+meshopt_simplify+write %.2f s as a process (peak %.0f MB; %.2f s in this one; %zu "
          "faces) | ratio %.2f (of the medians of %d runs: %.2f s / %.2f s = %.2f)\n",
          100 * ratio, target, ours.seconds, st["read"].get<double>(), st["clean"].get<double>(),
          st["decimate"].get<double>(), st["write"].get<double>(), j["peak_memory_mb"].get<double>(),
          j["output_faces"].get<std::size_t>(), peer.seconds, peer_peak_mb, peer_in_process, peer_faces,
          ours.seconds / peer.seconds, runs, median(our_times), median(peer_times),
          median(our_times) / median(peer_times));
    }
  }
  fs::remove_all(dir);
  return 0;
}
