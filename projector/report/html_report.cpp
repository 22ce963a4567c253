#include "projector/report/html_report.h"

#include <algorithm>

#include "meshprep/util/file.h"

namespace projector {

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    unsigned v = 0;
    for (std::size_t j = 0; j < 3; ++j) v = v << 8 | (j < n ? static_cast<unsigned char>(bytes[i + j]) : 0u);
    for (std::size_t j = 0; j < 4; ++j) o += j <= n ? k[(v >> (18 - 6 * j)) & 63] : '=';
  }
  return o;
}

std::string data_uri(const std::string& path, const std::string& mime) {
  return "data:" + mime + ";base64," + base64(meshprep::read_file(path));
}

std::string html_escape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&#39;";  // HTML and XML alike (JUnit attributes)
        break;
      default:
        o += c;
    }
  }
  return o;
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

void HtmlReport::heading(const std::string& text, int level) {
  const std::string l = std::to_string(level);
  body_ += "<h" + l + ">" + html_escape(text) + "</h" + l + ">\n";
}

void HtmlReport::paragraph(const std::string& text) { body_ += "<p>" + html_escape(text) + "</p>\n"; }

void HtmlReport::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  body_ += "<table><tr>";
  for (const auto& h : header) body_ += "<th>" + html_escape(h) + "</th>";
  body_ += "</tr>\n";
  for (const auto& r : rows) {
    body_ += "<tr>";
    for (const auto& c : r) body_ += "<td>" + html_escape(c) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlReport::figures(const std::vector<std::pair<std::string, std::string>>& items, int width_px) {
  body_ += "<div class=\"figs\">";
  for (const auto& [src, cap] : items)
    body_ += "<figure><a href=\"" + html_escape(src) + "\"><img src=\"" + html_escape(src) + "\" width=\"" +
             std::to_string(width_px) + "\"></a><figcaption>" + html_escape(cap) + "</figcaption></figure>";
  body_ += "</div>\n";
}

std::string HtmlReport::str() const {
  return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + html_escape(title_) +
         "</title>\n<style>body{font-family:sans-serif;max-width:1400px;margin:2em auto;color:#222}"
         "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px 10px;text-align:right}"
         "th{background:#f0f0f0}td:first-child{text-align:left}.figs{display:flex;flex-wrap:wrap;gap:12px}"
         "figure{margin:0}figcaption{font-size:90%;color:#555}</style></head><body>\n<h1>" +
         html_escape(title_) + "</h1>\n" + body_ + "</body></html>\n";
}

}  // namespace projector
