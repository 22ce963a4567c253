// A static file server for the preview site: HTTP/1.0, GET and HEAD,
// loopback only, one request at a time (a page and its few dozen files).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "meshprep/util/file.h"
#include "projector/preview/preview_site.h"

namespace projector {

namespace {

const char* content_type(const std::filesystem::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js") return "text/javascript; charset=utf-8";
  if (e == ".json") return "application/json";
  if (e == ".glsl") return "text/plain; charset=utf-8";
  if (e == ".png") return "image/png";
  if (e == ".jpg") return "image/jpeg";
  return "application/octet-stream";
}

void send_all(int fd, const std::string& s) {
  std::size_t sent = 0;
  while (sent < s.size()) {
    const ssize_t n = ::send(fd, s.data() + sent, s.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return;
    sent += std::size_t(n);
  }
}

/// Answers one request on `fd` from the files under `root`.
void answer(int fd, const std::filesystem::path& root) {
  char buf[4096];
  const ssize_t n = ::recv(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return;
  buf[n] = 0;
  char method[8] = {0}, target[2048] = {0};
  if (std::sscanf(buf, "%7s %2047s", method, target) != 2) return send_all(fd, "HTTP/1.0 400 Bad Request\r\n\r\n");
  const bool head = std::strcmp(method, "HEAD") == 0;
  if (!head && std::strcmp(method, "GET") != 0) return send_all(fd, "HTTP/1.0 405 Method Not Allowed\r\n\r\n");
  std::string path = target;
  path = path.substr(0, path.find_first_of("?#"));
  if (path.empty() || path.back() == '/') path += "index.html";
  std::error_code ec;
  const std::filesystem::path file = std::filesystem::weakly_canonical(root / path.substr(1), ec);
  const std::string r = root.string(), f = file.string();
  const bool inside = !ec && f.compare(0, r.size(), r) == 0 && (f.size() == r.size() || f[r.size()] == '/');
  if (!inside || !std::filesystem::is_regular_file(file, ec))
    return send_all(fd, "HTTP/1.0 404 Not Found\r\nContent-Length: 0\r\n\r\n");
  std::string body;
  try {
    body = meshprep::read_file(f);
  } catch (const std::exception&) {
    return send_all(fd, "HTTP/1.0 404 Not Found\r\nContent-Length: 0\r\n\r\n");
  }
  send_all(fd, "HTTP/1.0 200 OK\r\nContent-Type: " + std::string(content_type(file)) + "\r\nContent-Length: " +
                   std::to_string(body.size()) + "\r\nCache-Control: no-store\r\n\r\n" + (head ? std::string() : body));
}

}  // namespace

void serve_directory(const std::string& dir, int port, void (*on_ready)(const std::string& url)) {
  const std::filesystem::path root = std::filesystem::canonical(dir);
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  if (s < 0) throw std::runtime_error("serve: no socket: " + std::string(std::strerror(errno)));
  const int one = 1;
  ::setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(s, 16) != 0) {
    const std::string why = std::strerror(errno);
    ::close(s);
    throw std::runtime_error("serve: cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + why);
  }
  socklen_t len = sizeof a;
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len);
  if (on_ready) on_ready("http://127.0.0.1:" + std::to_string(ntohs(a.sin_port)) + "/");
  for (;;) {
    const int c = ::accept(s, nullptr, nullptr);
    if (c < 0) continue;
    answer(c, root);
    ::close(c);
  }
}

}  // namespace projector
