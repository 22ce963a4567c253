// Mesh I/O on the sample plaza (~1.4M triangles): panoprep's readers and
// writers, side by side with OpenMesh's readers on the same files. The
// "faces" counter shows what each reader returned (OpenMesh drops faces it
// cannot fit into a manifold half-edge structure).
//   build/bin/panoprep_bench_io [--benchmark_filter=...]
// PANOPREP_IO_DETAIL sets the plaza's detail (default 1); the files are
// written to $TMPDIR/panoprep-bench-io.
#include <benchmark/benchmark.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <cstdlib>
#include <filesystem>

#include "meshprep/io/mesh_io.h"
#include "samples/sample_scene.h"

namespace {

namespace fs = std::filesystem;

const fs::path& files_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / "panoprep-bench-io";
    fs::create_directories(d);
    samples::SampleOptions so;
    if (const char* d = std::getenv("PANOPREP_IO_DETAIL")) so.detail = std::atof(d);
    const meshprep::Mesh mesh = samples::build_sample_scene(so).mesh;
    for (const char* ext : {"glb", "obj", "ply", "off", "stl"})
      meshprep::write_mesh(mesh, (d / (std::string("plaza.") + ext)).string());
    return d;
  }();
  return dir;
}

std::string file(const char* ext) { return (files_dir() / (std::string("plaza.") + ext)).string(); }

void BM_panoprep_read(benchmark::State& st, const char* ext) {
  const std::string p = file(ext);
  std::size_t faces = 0;
  for (auto _ : st) {
    const meshprep::Mesh m = meshprep::read_mesh(p);
    faces = m.face_count();
    benchmark::DoNotOptimize(m.positions.data());
  }
  st.counters["faces"] = double(faces);
  st.counters["MB/s"] =
      benchmark::Counter(double(fs::file_size(p)) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_openmesh_read(benchmark::State& st, const char* ext) {
  using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;
  const std::string p = file(ext);
  std::size_t faces = 0;
  for (auto _ : st) {
    OMesh m;
    OpenMesh::IO::Options opt;
    if (!OpenMesh::IO::read_mesh(m, p, opt)) st.SkipWithError("OpenMesh could not read the file");
    faces = m.n_faces();
    benchmark::DoNotOptimize(m.n_vertices());
  }
  st.counters["faces"] = double(faces);
  st.counters["MB/s"] =
      benchmark::Counter(double(fs::file_size(p)) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_panoprep_write(benchmark::State& st, const char* ext) {
  const meshprep::Mesh m = meshprep::read_mesh(file("glb"));
  const std::string out = (files_dir() / (std::string("written.") + ext)).string();
  for (auto _ : st) meshprep::write_mesh(m, out);
  st.counters["faces"] = double(m.face_count());
}

}  // namespace

BENCHMARK_CAPTURE(BM_panoprep_read, glb, "glb")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_panoprep_read, obj, "obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_openmesh_read, obj, "obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_panoprep_read, ply, "ply")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_openmesh_read, ply, "ply")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_panoprep_read, off, "off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_openmesh_read, off, "off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_panoprep_read, stl, "stl")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_openmesh_read, stl, "stl")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_panoprep_write, glb, "glb")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_panoprep_write, obj, "obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_panoprep_write, ply, "ply")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
