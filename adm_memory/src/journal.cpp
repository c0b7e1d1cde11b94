#include "adm/memory/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

namespace adm::memory {
namespace {

using nlohmann::json;

// JSON has no NaN or infinity, and rejected input may hold them: spell those as strings.
json number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

double numberFrom(const json& j) {
  if (!j.is_string()) return j.get<double>();
  const auto text = j.get<std::string>();
  if (text == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  throw MemoryError("journal: not a number: " + text);
}

json positionJson(const Position& p) {
  return json::array({number(p.x()), number(p.y()), number(p.z())});
}

Position positionFrom(const json& j) {
  return Position(numberFrom(j.at(0)), numberFrom(j.at(1)), numberFrom(j.at(2)));
}

json encode(const Observation& o) {
  return {{"class", o.class_name},
          {"position", positionJson(o.position)},
          {"confidence", number(o.confidence)},
          {"source", o.source},
          {"sensor", o.sensor_id},
          {"absent", o.absent},
          {"stamp", number(o.stamp)}};
}

json encode(const SkillOutcome& o) {
  return {{"skill", o.skill},        {"entity", o.entity},     {"station", o.station_id},
          {"success", o.success},    {"verified", o.verified}, {"reason", o.reason},
          {"stamp", number(o.stamp)}};
}

json encode(const Assignment& a) { return {{"entity", a.entity}, {"assigned", a.assigned}}; }

json encode(const ResetRequest&) { return json::object(); }

json encode(const StaticMemory& s) {
  json stations = json::array();
  for (const auto& st : s.stations()) {
    stations.push_back({{"id", st.id},
                        {"position", positionJson(st.position)},
                        {"yaw", st.yaw},
                        {"size", {st.size.x(), st.size.y()}},
                        {"accepts", st.accepts}});
  }
  json regions = json::array();
  for (const auto& r : s.regions()) {
    json polygon = json::array();
    for (const auto& p : r.polygon) polygon.push_back({p.x(), p.y()});
    regions.push_back({{"name", r.name}, {"polygon", polygon}});
  }
  return {
      {"classes", s.classes()}, {"stations", stations}, {"regions", regions}, {"rules", s.rules()}};
}

json encode(const ExternalRejection& r) {
  return {{"reason", toString(r.reason)}, {"detail", r.detail}};
}

template <typename T>
constexpr const char* kindOf();
template <>
constexpr const char* kindOf<Observation>() {
  return "observation";
}
template <>
constexpr const char* kindOf<SkillOutcome>() {
  return "outcome";
}
template <>
constexpr const char* kindOf<Assignment>() {
  return "assignment";
}
template <>
constexpr const char* kindOf<ResetRequest>() {
  return "reset";
}
template <>
constexpr const char* kindOf<StaticMemory>() {
  return "static_memory";
}
template <>
constexpr const char* kindOf<ExternalRejection>() {
  return "external_rejection";
}

JournalInput decodeInput(const std::string& kind, const json& j) {
  if (kind == "observation") {
    Observation o;
    o.class_name = j.at("class").get<std::string>();
    o.position = positionFrom(j.at("position"));
    o.confidence = numberFrom(j.at("confidence"));
    o.source = j.at("source").get<std::string>();
    o.sensor_id = j.at("sensor").get<std::string>();
    o.absent = j.at("absent").get<bool>();
    o.stamp = numberFrom(j.at("stamp"));
    return o;
  }
  if (kind == "outcome") {
    SkillOutcome o;
    o.skill = j.at("skill").get<std::string>();
    o.entity = j.at("entity").get<EntityId>();
    o.station_id = j.at("station").get<std::string>();
    o.success = j.at("success").get<bool>();
    o.verified = j.at("verified").get<bool>();
    o.reason = j.at("reason").get<std::string>();
    o.stamp = numberFrom(j.at("stamp"));
    return o;
  }
  if (kind == "assignment") {
    return Assignment{j.at("entity").get<EntityId>(), j.at("assigned").get<bool>()};
  }
  if (kind == "reset") return ResetRequest{};
  if (kind == "static_memory") {
    std::vector<Station> stations;
    for (const auto& st : j.at("stations")) {
      // A journal written before stations had a size holds point stations.
      const auto size = st.value("size", std::vector<double>{0.0, 0.0});
      if (size.size() != 2) throw MemoryError("journal: a station's size is not [width, depth]");
      stations.push_back({st.at("id").get<std::string>(), positionFrom(st.at("position")),
                          st.at("yaw").get<double>(),
                          st.at("accepts").get<std::vector<std::string>>(),
                          Eigen::Vector2d(size[0], size[1])});
    }
    std::vector<Region> regions;
    for (const auto& r : j.at("regions")) {
      Region region{r.at("name").get<std::string>(), {}};
      for (const auto& p : r.at("polygon")) {
        region.polygon.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
      }
      regions.push_back(region);
    }
    return StaticMemory(j.at("classes").get<std::vector<std::string>>(), stations, regions,
                        j.at("rules").get<std::vector<std::string>>());
  }
  if (kind == "external_rejection") {
    const auto reason = rejectionFromString(j.at("reason").get<std::string>());
    if (!reason) throw MemoryError("journal: unknown rejection " + j.at("reason").dump());
    return ExternalRejection{*reason, j.at("detail").get<std::string>()};
  }
  throw MemoryError("journal: unknown entry kind '" + kind + "'");
}

}  // namespace

std::string staticMemoryJson(const StaticMemory& statics) { return encode(statics).dump(); }

StaticMemory staticMemoryFromJson(const std::string& text) {
  try {
    return std::get<StaticMemory>(decodeInput("static_memory", json::parse(text)));
  } catch (const json::exception& e) {
    throw MemoryError(std::string("static memory: malformed JSON: ") + e.what());
  }
}

std::string toJsonLine(const JournalEntry& entry) {
  json j;
  j["seq"] = entry.seq;
  j["now"] = entry.now;
  std::visit(
      [&j](const auto& input) {
        j["kind"] = kindOf<std::decay_t<decltype(input)>>();
        j["input"] = encode(input);
      },
      entry.input);
  j["accepted"] = entry.accepted;
  j["reason"] = entry.reason;
  j["entity"] = entry.entity;
  // Strings are checked at the boundary; should one slip through, it is written with U+FFFD
  // instead of failing the write.
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

JournalEntry fromJsonLine(const std::string& line) {
  try {
    const json j = json::parse(line);
    JournalEntry entry;
    entry.seq = j.at("seq").get<std::uint64_t>();
    entry.now = j.at("now").get<double>();
    entry.input = decodeInput(j.at("kind").get<std::string>(), j.at("input"));
    entry.accepted = j.at("accepted").get<bool>();
    entry.reason = j.at("reason").get<std::string>();
    entry.entity = j.at("entity").get<EntityId>();
    return entry;
  } catch (const json::exception& e) {
    throw MemoryError(std::string("journal: malformed entry: ") + e.what());
  }
}

std::string missionHeaderLine(const std::string& mission, std::uint64_t base_seq) {
  return json{{"mission", mission}, {"format", "adm-journal/2"}, {"base_seq", base_seq}}.dump();
}

namespace {

/// Reads a header line into `file`; false when the line is an entry.
constexpr std::size_t kChainSuffix = 28;  // ,"chain":"<16 hex digits>"}

/// An entry line as it was before its chain link was appended, and the link; nothing when
/// the line carries none.
std::optional<std::pair<std::string, std::string>> splitChain(const std::string& line) {
  if (line.size() < kChainSuffix + 2) return std::nullopt;
  const std::string tail = line.substr(line.size() - kChainSuffix);
  if (tail.rfind(",\"chain\":\"", 0) != 0 || tail.substr(kChainSuffix - 2) != "\"}") {
    return std::nullopt;
  }
  return std::make_pair(line.substr(0, line.size() - kChainSuffix) + "}", tail.substr(10, 16));
}

bool readHeader(const std::string& line, JournalFile& file) {
  if (line.rfind("{\"base_seq\"", 0) != 0 && line.rfind("{\"format\"", 0) != 0 &&
      line.rfind("{\"mission\"", 0) != 0) {
    return false;
  }
  try {
    const json j = json::parse(line);
    if (j.contains("seq") || !j.contains("mission")) return false;
    file.mission = j.at("mission").get<std::string>();
    file.base_seq = j.value("base_seq", std::uint64_t{0});
    file.chain = nextChainLink("", line);
    return true;
  } catch (const json::exception& e) {
    throw MemoryError(std::string("journal: malformed header: ") + e.what());
  }
}

}  // namespace

JournalFile readJournalFile(const std::string& path,
                            const std::function<void(const JournalEntry&, std::size_t)>& apply) {
  JournalFile file;
  std::ifstream in(path, std::ios::binary);
  if (!in) return file;  // no journal yet
  std::string line;
  std::size_t line_number = 0;
  std::uintmax_t offset = 0;
  while (std::getline(in, line)) {
    // Entries are written with their newline last, so a line without one is a torn write.
    if (in.eof()) {
      file.dropped_tail_lines = 1;
      break;
    }
    ++line_number;
    try {
      if (line_number == 1) {
        if (readHeader(line, file)) {
          offset += line.size() + 1;
          continue;
        }
        file.mission = "unnamed";  // written before journals had missions
      }
      if (!file.chain.empty()) {
        const auto linked = splitChain(line);
        if (!linked) throw MemoryError("journal: the entry carries no chain link");
        const std::string expected = nextChainLink(file.chain, linked->first);
        if (linked->second != expected) {
          throw MemoryError("journal: chain link " + linked->second + " where " + expected +
                            " was due: the entry was edited, or a line before it removed or "
                            "added");
        }
        file.chain = expected;
      }
      apply(fromJsonLine(line), line_number);
    } catch (const MemoryError& e) {
      throw MemoryError(path + ":" + std::to_string(line_number) + ": " + e.what());
    }
    offset += line.size() + 1;
  }
  file.valid_bytes = offset;
  return file;
}

JournalFile readJournalFile(const std::string& path) {
  std::vector<JournalEntry> entries;
  JournalFile file = readJournalFile(
      path, [&entries](const JournalEntry& entry, std::size_t) { entries.push_back(entry); });
  file.entries = std::move(entries);
  return file;
}

const char* toString(JournalStart start) {
  switch (start) {
    case JournalStart::kFresh:
      return "fresh";
    case JournalStart::kResume:
      return "resume";
    case JournalStart::kRotate:
      return "rotate";
  }
  return "unknown";
}

JournalStart decideJournalStart(const std::string& file_mission, const std::string& mission,
                                bool resume) {
  if (file_mission.empty()) return JournalStart::kFresh;
  if (resume || file_mission == mission) return JournalStart::kResume;
  return JournalStart::kRotate;
}

std::string rotatedJournalPath(const std::string& path, const std::string& old_mission) {
  namespace fs = std::filesystem;
  std::string safe = old_mission.empty() ? "unnamed" : old_mission;
  for (char& c : safe) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
    if (!ok) c = '_';
  }
  const fs::path original(path);
  const std::string base = (original.parent_path() / original.stem()).string() + "." + safe;
  std::string candidate = base + ".jsonl";
  std::error_code error;
  for (int n = 1; fs::exists(candidate, error); ++n) {
    candidate = base + "." + std::to_string(n) + ".jsonl";
  }
  return candidate;
}

FileJournal::FileJournal(const std::string& path, std::uintmax_t valid_bytes,
                         const std::string& mission, std::uint64_t base_seq,
                         const std::string& chain)
    : path_(path), size_(valid_bytes), chain_(chain) {
  std::error_code error;
  if (std::filesystem::exists(path, error)) {
    std::filesystem::resize_file(path, valid_bytes, error);
    if (error) throw MemoryError("journal: cannot trim " + path + ": " + error.message());
  } else if (std::filesystem::path(path).has_parent_path()) {
    std::filesystem::create_directories(std::filesystem::path(path).parent_path(), error);
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw MemoryError("journal: cannot open " + path + " for writing: " + std::strerror(errno));
  }
  if (valid_bytes == 0) {
    const std::string header = missionHeaderLine(mission, base_seq);
    writeLine(header);
    chain_ = nextChainLink("", header);
  }
}

std::string nextChainLink(const std::string& previous, const std::string& line) {
  std::uint64_t hash = 14695981039346656037ULL;  // FNV-1a 64 offset basis
  const auto mix = [&hash](const std::string& text) {
    for (const char c : text) {
      hash ^= static_cast<unsigned char>(c);
      hash *= 1099511628211ULL;  // FNV prime
    }
  };
  mix(previous);
  mix(line);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

FileJournal::~FileJournal() {
  if (fd_ >= 0) ::close(fd_);
}

std::string writeAll(int fd, const std::string& text) {
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? std::strerror(errno) : "no space written";
    written += static_cast<std::size_t>(n);
  }
  return {};
}

void FileJournal::writeLine(const std::string& line) {
  const std::string text = line + '\n';
  const std::string why = writeAll(fd_, text);
  if (!why.empty()) {
    // Cut off what part of the entry made it, so the file ends on a whole entry.
    if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0) {
      throw MemoryError("journal: write to " + path_ + " failed (" + why +
                        ") and the partial entry could not be cut off");
    }
    throw MemoryError("journal: write to " + path_ + " failed: " + why);
  }
  size_ += text.size();
}

void FileJournal::append(const JournalEntry& entry) {
  const std::string line = toJsonLine(entry);
  if (chain_.empty()) {  // a file from before chains: it stays without
    writeLine(line);
    return;
  }
  const std::string link = nextChainLink(chain_, line);
  writeLine(line.substr(0, line.size() - 1) + ",\"chain\":\"" + link + "\"}");
  chain_ = link;
}

void FileJournal::sync() {
  if (::fdatasync(fd_) != 0) {
    throw MemoryError("journal: sync of " + path_ + " failed: " + std::strerror(errno));
  }
}

}  // namespace adm::memory
