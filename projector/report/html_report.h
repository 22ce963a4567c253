// A small self-contained HTML report builder (escaped text, tables, images).
#pragma once

#include <string>
#include <vector>

namespace projector {

/// Text for HTML or XML, in elements and quoted attributes: & < > " ' escaped.
std::string html_escape(const std::string& s);

/// RFC 4648 base64 of `bytes` (padded).
std::string base64(const std::string& bytes);
/// A data: URI of a file's bytes (`mime`, e.g. "image/png"), for pages that
/// work offline as one file. Throws meshprep::InputError when unreadable.
std::string data_uri(const std::string& path, const std::string& mime);

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);
  void heading(const std::string& text, int level = 2);
  void paragraph(const std::string& text);
  /// A table; cells are text (escaped).
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
  /// Images with captions, side by side; paths relative to the report.
  void figures(const std::vector<std::pair<std::string, std::string>>& src_caption, int width_px = 480);
  /// Markup as is (the caller escapes what it must).
  void raw(const std::string& html) { body_ += html + "\n"; }
  std::string str() const;

 private:
  std::string title_, body_;
};

}  // namespace projector
