// Strict JPROG v1 reader. Contract: accepts exactly the grammar of formats/JPROG.md and nothing
// else; the first problem found, in line order, is reported with its 1-based line. Structure is
// checked first (so an edit that breaks a line is named), then the sample count and the SHA-256
// of the last line (so any other edit or a truncation is caught).
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "formats/jprog_syntax.hpp"
#include "base/number_text.hpp"
#include "base/sha256.hpp"
#include "robot/units.hpp"

namespace scara::formats {

namespace {

constexpr std::size_t kMaxLineBytes = 4096;

struct Line {
  std::string_view text;
  std::size_t offset = 0;  //!< byte offset of the line's first character
};

//! Splits on single spaces; an empty field (double space, edge space) makes it fail.
std::optional<std::vector<std::string_view>> split_fields(std::string_view text) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const auto space = text.find(' ', start);
    const auto field = text.substr(start, space == std::string_view::npos ? std::string_view::npos : space - start);
    if (field.empty()) return std::nullopt;
    fields.push_back(field);
    if (space == std::string_view::npos) return fields;
    start = space + 1;
  }
}

class Reader {
 public:
  Reader(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

  Expected<Program, JprogError> run();

 private:
  Unexpected<JprogError> fail(std::size_t line_index, std::string message) const {
    return Unexpected<JprogError>{JprogError{source_, static_cast<int>(line_index + 1), std::move(message)}};
  }
  Unexpected<JprogError> fail_here(std::string message) const { return fail(next_, std::move(message)); }
  Unexpected<JprogError> fail_integrity(std::size_t line_index, std::string message) const {
    Unexpected<JprogError> f = fail(line_index, std::move(message));
    f.error.kind = JprogError::Kind::integrity;
    return f;
  }

  bool at_end() const { return next_ >= lines_.size(); }
  std::string_view peek() const { return lines_[next_].text; }
  bool peek_key(std::string_view key) const {
    if (at_end()) return false;
    const auto t = peek();
    return t == key || (t.size() > key.size() && t.substr(0, key.size()) == key && t[key.size()] == ' ');
  }

  //! The value after "key " on the next line, or why not.
  std::optional<std::string> take(std::string_view key, std::string_view& value);

  std::optional<std::string> read_header(ProgramHeader& h, double& period_s,
                                         std::optional<robot::PenClearance>& clearance);
  std::optional<std::string> read_clearance(std::optional<robot::PenClearance>& clearance);
  std::optional<std::string> read_summary(ProgramSummary& s);
  std::optional<std::string> read_sample(std::string_view text, robot::ProgramSample& sample) const;

  std::string_view text_;
  std::string source_;
  std::vector<Line> lines_;
  std::size_t next_ = 0;
};

std::optional<std::string> Reader::take(std::string_view key, std::string_view& value) {
  if (at_end()) return concat("file ends where '", std::string(key), "' was expected (truncated?)");
  const auto t = peek();
  if (t.size() <= key.size() + 1 || t.substr(0, key.size()) != key || t[key.size()] != ' ')
    return concat("expected '", std::string(key), " <value>'");
  value = t.substr(key.size() + 1);
  ++next_;
  return std::nullopt;
}

std::optional<std::string> Reader::read_summary(ProgramSummary& s) {
  const auto scalar = [this](std::string_view name, double& out) -> std::optional<std::string> {
    std::string_view value;
    if (auto e = take("summary", value)) return e;
    --next_;
    const auto fields = split_fields(value);
    if (!fields || fields->size() != 2 || (*fields)[0] != name)
      return concat("expected 'summary ", std::string(name), " <number>'");
    const auto v = parse_fixed((*fields)[1], jprog::kSummaryDecimals);
    if (!v) return concat("summary ", std::string(name), ": expected a number with 6 decimals");
    out = *v;
    ++next_;
    return std::nullopt;
  };
  const auto four = [this](std::string_view name, std::array<double, robot::kJointCount>& out)
      -> std::optional<std::string> {
    std::string_view value;
    if (auto e = take("summary", value)) return e;
    --next_;
    const auto fields = split_fields(value);
    if (!fields || fields->size() != 5 || (*fields)[0] != name)
      return concat("expected 'summary ", std::string(name), "' and 4 numbers");
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      const auto v = parse_fixed((*fields)[j + 1], jprog::kSummaryDecimals);
      if (!v) return concat("summary ", std::string(name), ": expected numbers with 6 decimals");
      out[j] = *v;
    }
    ++next_;
    return std::nullopt;
  };
  if (auto e = scalar("duration_s", s.duration_s)) return e;
  if (auto e = scalar("drawn_length_mm", s.drawn_length_mm)) return e;
  if (auto e = scalar("penup_length_mm", s.penup_length_mm)) return e;
  if (auto e = scalar("penup_time_s", s.penup_time_s)) return e;
  {
    std::string_view value;
    if (auto e = take("summary", value)) return e;
    const auto fields = split_fields(value);
    if (!fields || fields->size() != 2 || (*fields)[0] != "lifts") {
      --next_;
      return "expected 'summary lifts <integer>'";
    }
    const auto v = parse_int((*fields)[1], 0, std::numeric_limits<int>::max());
    if (!v) {
      --next_;
      return "summary lifts: expected a non-negative integer";
    }
    s.lifts = static_cast<int>(*v);
  }
  if (auto e = four("peak_velocity_fraction", s.peak_velocity_fraction)) return e;
  if (auto e = four("peak_acceleration_fraction", s.peak_acceleration_fraction)) return e;
  if (auto e = scalar("quantization_error_max_mm", s.quantization_error_max_mm)) return e;
  if (auto e = scalar("quantization_error_rms_mm", s.quantization_error_rms_mm)) return e;
  if (auto e = scalar("reach_margin_mm", s.reach_margin_mm)) return e;
  return std::nullopt;
}

std::optional<std::string> Reader::read_header(ProgramHeader& h, double& period_s,
                                              std::optional<robot::PenClearance>& clearance) {
  std::string_view value;
  if (auto e = take(jprog::kMagic, value)) return "not a JPROG file: the first line must be 'JPROG 1'";
  if (value != std::to_string(kJprogVersion)) {
    --next_;
    return concat("unsupported JPROG version '", std::string(value), "' (this reader knows version 1)");
  }
  while (peek_key("note")) {
    const auto t = peek();
    const auto note = t.size() > 4 ? t.substr(5) : std::string_view{};
    if (t.size() == 5 || !jprog::is_line_text(note)) return "note: text has a control character or an edge space";
    h.notes.emplace_back(note);
    ++next_;
  }
  const auto text_field = [&](std::string_view key, std::string& out) -> std::optional<std::string> {
    if (auto e = take(key, value)) return e;
    if (!jprog::is_line_text(value)) {
      --next_;
      return concat(key, ": text has a control character or an edge space");
    }
    out = value;
    return std::nullopt;
  };
  const auto checked_field = [&](std::string_view key, std::string& out, bool (*valid)(std::string_view),
                                 std::string_view what) -> std::optional<std::string> {
    if (auto e = take(key, value)) return e;
    if (!valid(value)) {
      --next_;
      return concat(std::string(key), ": expected ", std::string(what));
    }
    out = value;
    return std::nullopt;
  };
  constexpr std::string_view kHex = "64 lowercase hex digits (SHA-256)";
  if (auto e = text_field("generator", h.generator)) return e;
  if (auto e = checked_field("photo_sha256", h.photo_sha256, jprog::is_hex64, kHex)) return e;
  if (auto e = text_field("robot_name", h.robot_name)) return e;
  if (auto e = checked_field("robot_fingerprint", h.robot_fingerprint, jprog::is_hex64, kHex)) return e;
  if (auto e = checked_field("calibration_model", h.calibration_model, jprog::is_word, "a word of [a-z0-9_.-]"))
    return e;
  if (auto e = checked_field("calibration_fingerprint", h.calibration_fingerprint, jprog::is_hex64, kHex)) return e;
  while (peek_key("option")) {
    take("option", value);
    const auto space = value.find(' ');
    const auto key = value.substr(0, space);
    const auto option_value = space == std::string_view::npos ? std::string_view{} : value.substr(space + 1);
    --next_;
    if (!jprog::is_word(key)) return "option: key must be a word of [a-z0-9_.-]";
    if (option_value.empty() || !jprog::is_line_text(option_value)) return concat("option ", std::string(key), ": needs a value");
    for (const auto& [k, v] : h.options)
      if (k == key) return concat("option ", std::string(key), " given twice");
    h.options.emplace_back(key, option_value);
    ++next_;
  }
  if (auto e = take("period_s", value)) return e;
  const auto period = parse_fixed(value, jprog::kTimeDecimals);
  if (!period || *period <= 0) {
    --next_;
    return "period_s: expected a positive number with 6 decimals";
  }
  period_s = *period;
  if (auto e = read_clearance(clearance)) return e;
  if (auto e = take("columns", value)) return e;
  if (value != jprog::kColumns) {
    --next_;
    return concat("columns: expected exactly '", std::string(jprog::kColumns), "'");
  }
  if (auto e = take("units", value)) return e;
  if (value != jprog::kUnits) {
    --next_;
    return concat("units: expected exactly '", std::string(jprog::kUnits), "'");
  }
  if (auto e = read_summary(h.summary)) return e;
  if (at_end() || peek() != "body") return at_end() ? "file ends before 'body' (truncated?)" : "expected 'body'";
  ++next_;
  return std::nullopt;
}

std::optional<std::string> Reader::read_clearance(std::optional<robot::PenClearance>& clearance) {
  if (!peek_key("pen_clearance")) return std::nullopt;
  std::string_view value;
  take("pen_clearance", value);
  --next_;
  const auto fields = split_fields(value);
  constexpr std::string_view kForm = "pen_clearance: expected 'd1_mm <number> stretch_mm <number>', 6 decimals, stretch >= 0";
  if (!fields || fields->size() != 4 || (*fields)[0] != "d1_mm" || (*fields)[2] != "stretch_mm") return std::string(kForm);
  const auto d1 = parse_fixed((*fields)[1], jprog::kSummaryDecimals);
  const auto stretch = parse_fixed((*fields)[3], jprog::kSummaryDecimals);
  if (!d1 || !stretch || *stretch < 0) return std::string(kForm);
  clearance = robot::PenClearance{*d1, *stretch};
  ++next_;
  return std::nullopt;
}

std::optional<std::string> Reader::read_sample(std::string_view text, robot::ProgramSample& sample) const {
  const auto fields = split_fields(text);
  if (!fields) return "sample: fields must be separated by single spaces";
  if (fields->size() != jprog::kSampleFields)
    return concat("sample: expected 14 fields, found ", std::to_string(fields->size()));
  const auto& f = *fields;
  const auto t = parse_fixed(f[0], jprog::kTimeDecimals);
  if (!t) return "sample t_s: expected a number with 6 decimals";
  if (f[1] != "0" && f[1] != "1") return "sample pen: expected 0 or 1";
  std::array<double, robot::kJointCount> q{};
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    const auto v = parse_fixed(f[2 + j], jprog::kJointDecimals);
    if (!v) return concat("sample ", std::string(robot::kJointNames[j]), ": expected a number with 7 decimals");
    q[j] = robot::joint_value_from_display(j, *v);
  }
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    const auto v = parse_int(f[6 + j], std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max());
    if (!v) return concat("sample goal", std::to_string(j + 1), ": expected an integer tick");
    sample.goal_tick[j] = static_cast<std::int32_t>(*v);
  }
  for (std::size_t j = 0; j < robot::kJointCount; ++j) {
    const auto v = parse_int(f[10 + j], 0, std::numeric_limits<std::uint16_t>::max());
    if (!v) return concat("sample speed", std::to_string(j + 1), ": expected an integer 0..65535");
    sample.moving_speed[j] = static_cast<std::uint16_t>(*v);
  }
  sample.t_s = *t;
  sample.pen_down = f[1] == "1";
  sample.q = robot::JointVector::from_array(q);
  return std::nullopt;
}

Expected<Program, JprogError> Reader::run() {
  if (text_.empty()) return fail(0, "empty file");
  if (!jprog::is_utf8(text_)) {
    // Name the first line holding the bad byte sequence.
    std::size_t line = 0, start = 0;
    for (std::size_t i = 0; i <= text_.size(); ++i)
      if (i == text_.size() || text_[i] == '\n') {
        if (!jprog::is_utf8(text_.substr(start, i - start))) break;
        ++line;
        start = i + 1;
      }
    return fail(line, "not valid UTF-8");
  }
  for (std::size_t start = 0; start < text_.size();) {
    const auto end = text_.find('\n', start);
    if (end == std::string_view::npos) {
      return fail_integrity(lines_.size(), "last line has no '\\n' ending (truncated?)");
    }
    const auto t = text_.substr(start, end - start);
    if (t.find('\r') != std::string_view::npos) return fail(lines_.size(), "carriage return: lines must end in '\\n' only");
    if (t.size() > kMaxLineBytes) return fail(lines_.size(), "line longer than 4096 bytes");
    lines_.push_back({t, start});
    start = end + 1;
  }

  Program program;
  if (auto e = read_header(program.header, program.body.period_s, program.body.clearance)) return fail_here(*e);

  auto& body = program.body;
  while (!at_end() && !peek_key("end")) {
    const auto t = peek();
    if (peek_key("segment")) {
      const auto fields = split_fields(t.substr(std::min<std::size_t>(t.size(), 8)));
      const auto kind = fields ? jprog::parse_segment_kind((*fields)[0]) : std::nullopt;
      if (t.size() <= 8 || !fields || !kind) return fail_here("segment: expected approach, lift, travel, plunge or draw <ring>");
      robot::ProgramSegment seg;
      seg.kind = *kind;
      seg.first_sample = body.samples.size();
      if (*kind == robot::SegmentKind::draw) {
        const auto ring = fields->size() == 2 ? parse_int((*fields)[1], 0, std::numeric_limits<int>::max()) : std::nullopt;
        if (!ring) return fail_here("segment draw: expected one ring number >= 0");
        seg.ring = static_cast<int>(*ring);
      } else if (fields->size() != 1) {
        return fail_here(concat("segment ", std::string((*fields)[0]), ": takes no ring number"));
      }
      body.segments.push_back(seg);
    } else {
      if (body.segments.empty()) return fail_here("sample before the first 'segment' line");
      robot::ProgramSample sample;
      if (auto e = read_sample(t, sample)) return fail_here(*e);
      body.samples.push_back(sample);
      ++body.segments.back().sample_count;
    }
    ++next_;
  }
  if (at_end()) return fail_integrity(next_, "file ends without its 'end <count> <sha256>' line (truncated?)");

  const auto end_fields = split_fields(peek());
  if (!end_fields || end_fields->size() != 3 || !jprog::is_hex64((*end_fields)[2]))
    return fail_here("expected 'end <sample count> <sha256>'");
  const auto count = parse_int((*end_fields)[1], 0, std::numeric_limits<std::int64_t>::max());
  if (!count) return fail_here("end: sample count must be a non-negative integer");
  if (static_cast<std::size_t>(*count) != body.samples.size())
    return fail_integrity(next_, concat("end: says ", std::to_string(*count), " samples but the body holds ", std::to_string(body.samples.size()), " (lines lost or added)"));
  const auto digest = sha256_hex(text_.substr(0, lines_[next_].offset));
  if (digest != (*end_fields)[2])
    return fail_integrity(next_, "end: SHA-256 of the lines before does not match (the file was edited or corrupted)");
  if (next_ + 1 != lines_.size()) return fail(next_ + 1, "text after the 'end' line");
  return program;
}

}  // namespace

Expected<Program, JprogError> read_jprog(std::string_view text, const std::string& source) {
  return Reader(text, source).run();
}

Expected<Program, JprogError> load_jprog(const std::string& path) {
  if (auto why = unreadable_reason(path)) return Unexpected<JprogError>{JprogError{path, 0, concat("cannot read: ", *why)}};
  // 2 million samples (the compiler's limit) take about 250 MB.
  constexpr std::size_t kMaxBytes = std::size_t{512} << 20;
  const auto text = read_file(path, kMaxBytes);
  if (!text) return Unexpected<JprogError>{JprogError{path, 0, "cannot read the file"}};
  if (text->size() > kMaxBytes) return Unexpected<JprogError>{JprogError{path, 0, "larger than 512 MiB, not a program"}};
  return read_jprog(*text, path);
}

}  // namespace scara::formats
