#include "compiler/cli/report_inputs.hpp"

#include <algorithm>

#include "base/number_text.hpp"

namespace scara::compiler::cli {

using scara::concat;

std::string CsvError::describe() const {
  return line > 0 ? concat(source, ":", std::to_string(line), ": ", message) : concat(source, ": ", message);
}

std::optional<double> parse_decimal(std::string_view text) {
  const auto dot = text.find('.');
  if (dot == std::string_view::npos) {
    const auto whole = scara::parse_int(text, -99999999, 99999999);
    return whole ? std::optional<double>(static_cast<double>(*whole)) : std::nullopt;
  }
  if (text == concat("-0.", std::string(text.size() - dot - 1, '0'))) return 0.0;  // printf's negative zero
  return scara::parse_fixed(text, static_cast<int>(text.size() - dot - 1));
}

namespace {

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

//! Calls row(fields, fail, line number) for every line after the header; fail(message) records the first error.
template <class Row>
std::optional<CsvError> for_each_row(std::string_view text, const std::string& source, std::string_view header,
                                     std::size_t field_count, Row row) {
  int line_number = 0;
  std::optional<CsvError> error;
  std::size_t start = 0;
  while (start < text.size() && !error) {
    const auto end = text.find('\n', start);
    std::string_view line = text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    start = end == std::string_view::npos ? text.size() : end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const auto fail = [&](std::string message) { error = CsvError{source, line_number, std::move(message)}; };
    if (line_number == 1) {
      if (line != header) fail(concat("expected the header '", header, "'"));
      continue;
    }
    if (line.empty()) continue;
    const auto fields = split_fields(line);
    if (fields.size() != field_count)
      fail(concat("expected ", std::to_string(field_count), " fields, found ",
                  std::to_string(fields.size())));
    else
      row(fields, fail, line_number);
  }
  if (!error && line_number == 0) error = CsvError{source, 0, "empty file"};
  return error;
}

}  // namespace

Expected<std::vector<RunLogRow>, CsvError> parse_run_log(std::string_view text, const std::string& source) {
  std::vector<RunLogRow> rows;
  const auto error = for_each_row(text, source, kRunLogHeader, 14, [&](const auto& f, const auto& fail, int line) {
    RunLogRow r;
    r.line = line;
    r.phase = std::string(f[0]);
    if (r.phase != "approach" && r.phase != "program" && r.phase != "lift")
      return fail(concat("unknown phase '", f[0], "'"));
    const auto sample = scara::parse_int(f[1], 0, INT64_MAX / 2);
    const auto t = parse_decimal(f[2]);
    const auto late = parse_decimal(f[3]);
    const auto bytes = scara::parse_int(f[13], 0, 1 << 20);
    if (!sample || !t || !late || !bytes) return fail("sample, t_s, lateness_us or bus_bytes is not a number");
    r.sample = *sample, r.t_s = *t, r.lateness_us = *late, r.bus_bytes = *bytes;
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      const auto goal = scara::parse_int(f[4 + j], -(1 << 30), 1 << 30);
      if (!goal) return fail(concat("goal_", robot::kJointNames[j], " is not an integer"));
      r.goal_tick[j] = *goal;
      if (f[8 + j].empty()) continue;
      const auto present = scara::parse_int(f[8 + j], -(1 << 30), 1 << 30);
      if (!present) return fail(concat("present_", robot::kJointNames[j], " is not an integer"));
      r.present_tick[j] = *present;
    }
    if (!f[12].empty()) {
      r.following_error = parse_decimal(f[12]);
      if (!r.following_error) return fail("following_error is not a number");
    }
    rows.push_back(std::move(r));
  });
  if (error) return Unexpected(*error);
  return rows;
}

std::optional<CsvError> check_log_against_program(const std::vector<RunLogRow>& rows,
                                                  const robot::SampledProgram& program, const std::string& source) {
  const auto ticks = [](const auto& goal) {
    return concat(std::to_string(goal[0]), " ", std::to_string(goal[1]), " ", std::to_string(goal[2]), " ", std::to_string(goal[3]));
  };
  for (const auto& r : rows) {
    if (r.phase != "program") continue;
    const auto sample = static_cast<std::size_t>(r.sample);
    if (sample >= program.samples.size())
      return CsvError{source, r.line,
                      concat("sample ", std::to_string(r.sample), " is past the program's end (",
                             std::to_string(program.samples.size()),
                             " samples): a log of another program?")};
    const auto& goal = program.samples[sample].goal_tick;
    if (!std::equal(goal.begin(), goal.end(), r.goal_tick.begin()))
      return CsvError{source, r.line,
                      concat("sample ", std::to_string(r.sample), ": goal ticks ", ticks(r.goal_tick),
                             " are not the program's ", ticks(goal), ": a log of another program?")};
  }
  return std::nullopt;
}

Expected<std::vector<VerifyRow>, CsvError> parse_verify_csv(std::string_view text, const std::string& source) {
  std::vector<VerifyRow> rows;
  const auto error = for_each_row(text, source, kVerifyHeader, 5, [&](const auto& f, const auto& fail, int) {
    const auto ring = scara::parse_int(f[0], 0, 1 << 30);
    const auto s = parse_decimal(f[1]), x = parse_decimal(f[2]), y = parse_decimal(f[3]), e = parse_decimal(f[4]);
    if (!ring || !s || !x || !y || !e) return fail("expected an integer ring and four decimal numbers");
    if (*e < 0) return fail("error_mm is negative");
    rows.push_back({*ring, *s, *x, *y, *e});
  });
  if (error) return Unexpected(*error);
  return rows;
}

}  // namespace scara::compiler::cli
