#include "adm/planner/skills.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace adm::planner {
namespace {

using memory::MemoryError;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw MemoryError("skills: " + where + ": " + what);
}

ArgType argType(const std::string& name, const std::string& where) {
  if (name == "entity") return ArgType::kEntity;
  if (name == "station") return ArgType::kStation;
  if (name == "pose") return ArgType::kPose;
  fail(where, "unknown argument type '" + name + "' (entity, station or pose)");
}

SkillSignature parseSkill(const std::string& name, const YAML::Node& node,
                          const std::string& where) {
  SkillSignature skill;
  skill.name = name;
  if (!node.IsMap()) fail(where, "must be a map");
  if (const YAML::Node args = node["args"]) {
    if (!args.IsMap()) fail(where + ".args", "must map argument names to types");
    for (const auto& arg : args) {
      ArgSpec spec{arg.first.as<std::string>(), {}};
      std::stringstream types(arg.second.as<std::string>());
      for (std::string type; std::getline(types, type, '|');) {
        spec.accepts.push_back(argType(type, where + ".args." + spec.name));
      }
      skill.args.push_back(spec);
    }
  }
  const std::string hand = node["hand"] ? node["hand"].as<std::string>() : "any";
  if (hand == "any")
    skill.hand = Hand::kAny;
  else if (hand == "empty")
    skill.hand = Hand::kEmpty;
  else if (hand == "holding")
    skill.hand = Hand::kHolding;
  else
    fail(where + ".hand", "must be any, empty or holding");
  const std::string effect = node["effect"] ? node["effect"].as<std::string>() : "none";
  if (effect == "none")
    skill.effect = Effect::kNone;
  else if (effect == "pick")
    skill.effect = Effect::kPick;
  else if (effect == "place")
    skill.effect = Effect::kPlace;
  else
    fail(where + ".effect", "must be pick or place");
  if (skill.effect == Effect::kPick && !skill.takes(ArgType::kEntity)) {
    fail(where, "a pick skill needs an entity argument");
  }
  if (skill.effect == Effect::kPlace && !skill.takes(ArgType::kStation)) {
    fail(where, "a place skill needs a station argument");
  }
  if (const YAML::Node statuses = node["statuses"]) {
    for (const auto& s : statuses) {
      const auto status = memory::statusFromString(s.as<std::string>());
      if (!status) fail(where + ".statuses", "unknown status '" + s.as<std::string>() + "'");
      skill.statuses.push_back(*status);
    }
  }
  if (node["after"]) skill.after = node["after"].as<std::string>();
  if (node["runs"]) skill.runs = node["runs"].as<std::string>();
  if (node["runs_at_station"]) skill.runs_at_station = node["runs_at_station"].as<std::string>();
  return skill;
}

}  // namespace

const char* toString(ArgType type) {
  switch (type) {
    case ArgType::kEntity:
      return "entity";
    case ArgType::kStation:
      return "station";
    case ArgType::kPose:
      return "pose";
  }
  return "unknown";
}

bool SkillSignature::takes(ArgType type) const {
  return std::any_of(args.begin(), args.end(), [type](const ArgSpec& a) {
    return std::find(a.accepts.begin(), a.accepts.end(), type) != a.accepts.end();
  });
}

SkillProfile::SkillProfile(std::string name, std::vector<SkillSignature> skills)
    : name_(std::move(name)), skills_(std::move(skills)) {}

const SkillSignature* SkillProfile::find(const std::string& name) const {
  for (const auto& skill : skills_) {
    if (skill.name == name) return &skill;
  }
  return nullptr;
}

std::map<std::string, SkillProfile> parseSkillProfiles(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail("YAML", e.what());
  }
  if (!root.IsMap()) fail("document", "must map profile names to skills");
  std::map<std::string, SkillProfile> profiles;
  for (const auto& profile : root) {
    const std::string name = profile.first.as<std::string>();
    if (!profile.second.IsMap()) fail(name, "must map skill names to signatures");
    std::vector<SkillSignature> skills;
    for (const auto& skill : profile.second) {
      skills.push_back(parseSkill(skill.first.as<std::string>(), skill.second,
                                  name + "." + skill.first.as<std::string>()));
    }
    for (const auto& skill : skills) {
      const bool known = std::any_of(skills.begin(), skills.end(), [&](const SkillSignature& s) {
        return s.name == skill.after;
      });
      if (!skill.after.empty() && !known) {
        fail(name + "." + skill.name + ".after", "unknown skill '" + skill.after + "'");
      }
    }
    profiles.emplace(name, SkillProfile(name, std::move(skills)));
  }
  return profiles;
}

std::map<std::string, SkillProfile> loadSkillProfiles(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MemoryError("skills: cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return parseSkillProfiles(text.str());
}

Step boundToHeld(Step step, const SkillProfile& skills, EntityId held) {
  const SkillSignature* skill = skills.find(step.skill);
  if (skill != nullptr && skill->effect == Effect::kPlace && step.entity == 0) step.entity = held;
  return step;
}

}  // namespace adm::planner
