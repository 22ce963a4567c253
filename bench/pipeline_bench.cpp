// Whole-process decimation: `panoprep decimate` (load, clean, decimate,
// write; the real program, run as a child process) against the time of
// loading the same OBJ, running meshopt_simplify to the same face count and
// writing the result, as a child process too (this program with --peer:
// both start, fault in their memory and exit alike; the time of the same
// work inside this process is printed beside it). One line a case: seconds of each
// (the fastest of three runs: this VM's timings vary by up to 40 %), their
// ratio, the child's peak memory and its stage times.
//   build/bin/panoprep_bench_pipeline [DETAIL...]   (default: 0.527 = ~400k faces, 1.863 = ~5M)
#include <meshoptimizer.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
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
#include "projector/layout.h"
#include "samples/sample_scene.h"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Load, meshopt_simplify to `target` faces, write: the peer's whole process.
double peer_pipeline(const std::string& in, const std::string& out, std::size_t target, std::size_t* faces) {
  const auto t = Clock::now();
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
  return since(t);
}

}  // namespace

int main(int argc, char** argv) {
  meshprep::use_large_pages(argv);  // the same memory settings as panoprep's: the peer loads as fast
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  if (argc == 5 && std::string(argv[1]) == "--peer") {  // the peer as a process of its own, like panoprep
    std::size_t faces = 0;
    peer_pipeline(argv[2], argv[3], std::strtoull(argv[4], nullptr, 10), &faces);
    std::printf("%zu\n", faces);
    return 0;
  }
  std::vector<double> details;
  for (int i = 1; i < argc; ++i) details.push_back(std::atof(argv[i]));
  if (details.empty()) details = {0.527, 1.863};
  const fs::path exe = fs::canonical("/proc/self/exe").parent_path() / "panoprep";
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
      double peer = 1e30, peer_in_process = 1e30, ours = 1e30;
      nlohmann::json j;
      const std::string report = (dir / "report.json").string();
      const std::string cmd = exe.string() + " decimate " + obj + " -o " + (dir / "out.obj").string() + " --faces " +
                              std::to_string(target) + " --layout " + layout + " --report " + report + " -q";
      const std::string peer_cmd = fs::canonical("/proc/self/exe").string() + " --peer " + obj + " " +
                                   (dir / "peer.obj").string() + " " + std::to_string(target);
      for (int run = 0; run < 3; ++run) {
        peer_in_process =
            std::min(peer_in_process, peer_pipeline(obj, (dir / "peer.obj").string(), target, &peer_faces));
        auto t = Clock::now();
        FILE* child = ::popen(peer_cmd.c_str(), "r");
        if (!child || std::fscanf(child, "%zu", &peer_faces) != 1 || ::pclose(child) != 0) {
          std::printf("  the peer process failed: %s\n", peer_cmd.c_str());
          return 1;
        }
        peer = std::min(peer, since(t));
        t = Clock::now();
        const int rc = std::system(cmd.c_str());
        const double s = since(t);
        if (rc != 0) {
          std::printf("  panoprep decimate failed (%d): %s\n", rc, cmd.c_str());
          return 1;
        }
        if (s < ours) {
          ours = s;
          std::ifstream(report) >> j;  // the stage times of the fastest run
        }
      }
      rusage ru{};
      getrusage(RUSAGE_CHILDREN, &ru);  // the largest child so far
      const auto& st = j["stage_seconds"];
      std::printf(
          "  %.1f %% = %zu faces: panoprep %.2f s (read %.2f, clean %.2f, decimate %.2f, write %.2f; peak %.0f MB, "
          "%zu faces) | load+meshopt_simplify+write %.2f s as a process (%.2f s in this one; %zu faces) | ratio "
          "%.2f\n",
          100 * ratio, target, ours, st["read"].get<double>(), st["clean"].get<double>(), st["decimate"].get<double>(),
          st["write"].get<double>(), double(ru.ru_maxrss) / 1024.0, j["output_faces"].get<std::size_t>(), peer,
          peer_in_process, peer_faces, ours / peer);
    }
  }
  fs::remove_all(dir);
  return 0;
}
