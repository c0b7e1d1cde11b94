#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "adm/memory/types.hpp"

namespace adm::memory {

/// Reliability of one evidence source: w(o) in Eq. 4, and whether it is remote.
struct SourceConfig {
  double weight = 1.0;
  /// Remote evidence (the drone) passes the acceptance filter; local evidence can verify.
  bool remote = true;
};

/// Parameters of the dynamic memory. Defaults are the paper's where it gives them
/// (beta = 18, acceptance 0.55) and documented choices elsewhere (config/memory.yaml).
struct MemoryConfig {
  double association_radius = 0.5;     ///< r_assoc of Eq. 3, metres
  double decay_horizon = 18.0;         ///< beta of Eq. 4, in Time units
  double acceptance_threshold = 0.55;  ///< remote sigma-hat below this is rejected
  double verified_threshold = 0.55;    ///< local sigma-hat at or above this resets the belief
  double pose_tolerance = 0.10;        ///< metres: same candidate, and pose-change filter
  double confidence_tolerance = 0.05;  ///< confidence-change filter of C_t
  double prune_threshold = 0.05;       ///< candidates with less support are pruned
  double station_radius = 0.0;         ///< metres: a container seen this close to a station is
                                       ///< in it, delivered, not a candidate (0: no check)
  std::size_t max_candidates = 8;      ///< bound on candidates per entity
  std::size_t max_entities = 5000;     ///< bound on records (about 3 KB each in a snapshot)
  /// The static-memory baseline (Chaplot et al. 2020): sightings are taken for this many
  /// seconds from the first one, the initial scan, and refused after it; absences and skill
  /// outcomes still apply (the plan's progress). 0: off, memory is dynamic.
  double initial_scan = 0.0;
  /// The unfiltered-dynamic baseline (Wang et al. 2026): every accepted remote report is a
  /// record of its own, never merged with another, so the history grows with each report.
  /// Local (onboard) evidence and absences still apply to the nearest record. false: off.
  bool keep_reports_apart = false;
  double max_stamp_future = 1.0;  ///< evidence stamped later than now + this is rejected
  double max_stamp_age = 60.0;    ///< evidence older than now - this is rejected
  std::map<std::string, SourceConfig> sources{{"aerial", {0.8, true}}, {"onboard", {1.0, false}}};
  /// Verified successes of these skills advance the status (skill name -> new status).
  /// memory_server takes them from the skills file's effects (statusSkillsOf); these are
  /// config/skills.yaml's, for the cores that read no file.
  std::map<std::string, Status> status_skills{{"grasp", Status::kGrasped},
                                              {"deliver", Status::kDelivered},
                                              {"place_inside_bin", Status::kDelivered}};

  /// Every inconsistency of the parameters, one message each; empty when usable.
  std::vector<std::string> problems() const;
};

/// The skills whose verified success advances a status, from the text of a skills file
/// (config/skills.yaml: profiles of skills): `effect: pick` -> grasped, `effect: place` ->
/// delivered, over every profile. Throws MemoryError for text that is not such a file, or a
/// skill that two profiles give different effects.
std::map<std::string, Status> statusSkillsOf(const std::string& skills_yaml);
/// The same from a file; throws MemoryError naming it when it cannot be read.
std::map<std::string, Status> loadStatusSkills(const std::string& path);

}  // namespace adm::memory
