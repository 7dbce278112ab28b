#include "compiler/cli/report_html.hpp"

#include <algorithm>

#include "compiler/cli/report_assets.hpp"
#include "base/number_text.hpp"
#include "formats/svg.hpp"

namespace scara::compiler::cli {

using scara::concat;

std::string html_text(std::string_view text) { return formats::xml_escape(text); }

std::string html_table(const std::vector<std::string>& head, const std::vector<std::vector<std::string>>& rows,
                       const std::vector<std::size_t>& numeric_columns) {
  std::string out = "<table>\n<tr>";
  for (const auto& h : head) out += concat("<th>", h, "</th>");
  out += "</tr>\n";
  for (const auto& row : rows) {
    out += "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c) {
      const bool numeric = std::find(numeric_columns.begin(), numeric_columns.end(), c) != numeric_columns.end();
      out += concat(numeric ? "<td class=\"num\">" : "<td>", row[c], "</td>");
    }
    out += "</tr>\n";
  }
  return out + "</table>\n";
}

std::string html_section(std::string_view id, std::string_view title, std::string_view body) {
  return concat("<section id=\"", html_text(id), "\" class=\"report-section\">\n<h2>", html_text(title), "</h2>\n",
                body, "</section>\n");
}

std::string html_missing(std::string_view what) { return concat("<p class=\"missing\">", html_text(what), "</p>\n"); }

std::string html_page(std::string_view title, std::string_view subtitle, const std::vector<PageSection>& sections) {
  std::string out = concat("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>",
                           html_text(title), "</title>\n<style>", kReportCss, "</style>\n<script>", kReportErrorScript,
                           "</script>\n</head>\n<body>\n<h1>", html_text(title), "</h1>\n<p class=\"hint\">",
                           html_text(subtitle), "</p>\n<nav>");
  for (const auto& s : sections) out += concat("<a href=\"#", html_text(s.id), "\">", html_text(s.title), "</a>");
  out += "</nav>\n";
  for (const auto& s : sections) out += s.html;
  out += concat("<div id=\"readout\"></div>\n<script>", kReportScript, "</script>\n</body>\n</html>\n");
  return out;
}

}  // namespace scara::compiler::cli
