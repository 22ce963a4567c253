#include "tests/test_util.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <sstream>

#include "meshprep/util/log.h"

namespace testutil {

namespace {
// The suite's output is gtest's: no progress lines or warnings of the
// library calls in it (the tests of those lines set the level they need).
const bool quiet = (meshprep::log::set_level(meshprep::log::Level::Quiet), true);
}  // namespace

ScratchDir::ScratchDir() {
  static std::atomic<int> counter{0};
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "scratch";
  for (auto& c : name)
    if (c == '/') c = '_';
  dir_ = std::filesystem::temp_directory_path() /
         ("panoprep-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" + name);
  std::filesystem::create_directories(dir_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

meshprep::Mesh make_cube(const glm::dvec3& lo, double s) {
  meshprep::Mesh m;
  for (int i = 0; i < 8; ++i) m.positions.push_back(lo + s * glm::dvec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  // Outward, counter-clockwise seen from outside.
  const unsigned f[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                             {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (int i = 0; i < 12; ++i) {
    m.faces.emplace_back(f[i][0], f[i][1], f[i][2]);
    m.face_source.push_back(i);
  }
  return m;
}

meshprep::Mesh make_sphere(int nu, int nv, double r) {
  meshprep::Mesh m;
  m.positions.push_back({0, r, 0});
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
      m.positions.push_back(r * glm::dvec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)));
    }
  m.positions.push_back({0, -r, 0});
  auto at = [&](int j, int i) { return static_cast<std::uint32_t>(1 + (j - 1) * nu + (i % nu)); };
  for (int i = 0; i < nu; ++i) m.faces.emplace_back(0, at(1, i + 1), at(1, i));
  for (int j = 1; j < nv - 1; ++j)
    for (int i = 0; i < nu; ++i) {
      m.faces.emplace_back(at(j, i), at(j, i + 1), at(j + 1, i + 1));
      m.faces.emplace_back(at(j, i), at(j + 1, i + 1), at(j + 1, i));
    }
  const auto last = static_cast<std::uint32_t>(m.positions.size() - 1);
  for (int i = 0; i < nu; ++i) m.faces.emplace_back(last, at(nv - 1, i), at(nv - 1, i + 1));
  m.face_source.resize(m.faces.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) m.face_source[f] = static_cast<std::uint32_t>(f);
  return m;
}

meshprep::Mesh make_grid(int n, double size) {
  meshprep::Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.positions.emplace_back(size * i / n, 0.0, size * j / n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const unsigned a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      m.faces.emplace_back(a, c, b);  // +Y facing
      m.faces.emplace_back(a, d, c);
      m.face_source.push_back(static_cast<unsigned>(m.face_source.size()));
      m.face_source.push_back(static_cast<unsigned>(m.face_source.size()));
    }
  return m;
}

void expect_input_error(const std::function<void()>& fn, const std::string& file, const std::string& problem) {
  try {
    fn();
    ADD_FAILURE() << "expected an InputError about '" << problem << "' in " << file;
  } catch (const meshprep::InputError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos)
        << "message '" << e.what() << "' lacks '" << problem << "'";
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected an InputError, got another exception: " << e.what();
  }
}

int count_temporaries(const std::filesystem::path& dir) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) ++n;
  return n;
}

projector::Layout layout_of(std::initializer_list<glm::dvec3> positions) {
  projector::Layout l;
  for (const glm::dvec3& p : positions) {
    projector::Probe pr;
    pr.name = "p" + std::to_string(l.probes.size());
    pr.position = p;
    l.probes.push_back(pr);
  }
  return l;
}

}  // namespace testutil
