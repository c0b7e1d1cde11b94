#pragma once

#include <map>
#include <string>
#include <vector>

#include "adm/planner/types.hpp"

namespace adm::planner {

enum class ArgType { kEntity, kStation, kPose };
enum class Hand { kAny, kEmpty, kHolding };
enum class Effect { kNone, kPick, kPlace };

const char* toString(ArgType type);

/// One typed argument of a skill; `accepts` lists the types it may take.
struct ArgSpec {
  std::string name;
  std::vector<ArgType> accepts;
};

/// The signature and preconditions of one skill, from config/skills.yaml.
struct SkillSignature {
  std::string name;
  std::vector<ArgSpec> args;
  Hand hand = Hand::kAny;
  Effect effect = Effect::kNone;
  std::vector<Status> statuses;  ///< allowed statuses of the entity argument; empty: any
  std::string after;             ///< prerequisite skill on the same target
  /// The executor's primitive this skill runs (`runs`), and the one it runs instead when
  /// its target is a station (`runs_at_station`; empty: the same). Names, read by
  /// adm_manipulation's skillRoutes; the planner does not use them.
  std::string runs;
  std::string runs_at_station;
  bool takes(ArgType type) const;
};

/// A named set of skills the robot exposes.
class SkillProfile {
 public:
  SkillProfile() = default;
  SkillProfile(std::string name, std::vector<SkillSignature> skills);
  /// The skill with this name, or nullptr.
  const SkillSignature* find(const std::string& name) const;
  const std::string& name() const { return name_; }
  const std::vector<SkillSignature>& skills() const { return skills_; }

 private:
  std::string name_;
  std::vector<SkillSignature> skills_;
};

/// The step as it is dispatched: a step of a place skill that names no entity acts on the
/// held one, so the goal says which can it delivers instead of leaving the executor to find
/// it again.
Step boundToHeld(Step step, const SkillProfile& skills, EntityId held);

/// Parse every profile of a skills YAML text. Throws memory::MemoryError naming the key.
std::map<std::string, SkillProfile> parseSkillProfiles(const std::string& yaml_text);
/// Read a skills YAML file. Throws memory::MemoryError.
std::map<std::string, SkillProfile> loadSkillProfiles(const std::string& path);

}  // namespace adm::planner
