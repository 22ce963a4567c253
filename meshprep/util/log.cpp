#include "meshprep/util/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace meshprep::log {

namespace {
std::atomic<int> g_level{static_cast<int>(Level::Normal)};
std::mutex g_mutex;
void emit(const char* prefix, const std::string& msg) {
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "%s%s\n", prefix, msg.c_str());
}
}  // namespace

void set_level(Level l) { g_level = static_cast<int>(l); }
Level level() { return static_cast<Level>(g_level.load()); }
void info(const std::string& msg) {
  if (g_level >= 1) emit("", msg);
}
void warn(const std::string& msg) {
  if (g_level >= 1) emit("warning: ", msg);
}
void debug(const std::string& msg) {
  if (g_level >= 2) emit("", msg);
}

}  // namespace meshprep::log
