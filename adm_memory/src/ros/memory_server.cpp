#include "memory_server.hpp"

#include <unistd.h>

#include <adm/MemoryChange.h>
#include <adm/MemorySnapshot.h>
#include <geometry_msgs/PoseStamped.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <visualization_msgs/MarkerArray.h>

#include "conversions.hpp"

namespace adm::memory {
namespace conv = ros_conversions;

void MemoryServer::JournalGuard::append(const JournalEntry& entry) {
  try {
    file_.append(entry);
    error_.clear();  // the disk has room again
  } catch (const std::exception& e) {
    // Memory stays usable; diagnostics turn to ERROR so the operator sees persistence is off,
    // and outcomes are not acknowledged (see applyOutcome).
    error_ = e.what();
    ++failures_;
    ROS_ERROR_STREAM_THROTTLE_NAMED(5.0, "memory", e.what());
  }
}

MemoryServer::MemoryServer(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_) {
  if (!readParameters()) throw MemoryError("memory_server: invalid parameters (see log)");
  memory_ = std::make_unique<DynamicMemory>(config_);
  restoreJournal();
  if (!settings_.static_memory_path.empty()) {
    StaticMemory statics = loadStaticMemory(settings_.static_memory_path);
    if (!(statics == memory_->staticMemory())) {
      memory_->setStaticMemory(std::move(statics), ros::Time::now().toSec());
    }
  }
  if (memory_->staticMemory().classes().empty()) {
    ROS_WARN_NAMED("memory",
                   "No static memory loaded: every observation is rejected as "
                   "unknown_class until ~load_static_memory is called.");
  }

  records_pub_ = nh_.advertise<adm::MemorySnapshot>("memory/records", 1, true);
  changes_pub_ = nh_.advertise<adm::MemoryChange>("memory/changes", 100);
  markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("memory/markers", 1, true);
  for (const auto& topic : settings_.observation_topics) {
    observation_subs_.push_back(nh_.subscribe(topic, settings_.queue_size,
                                              &MemoryServer::onObservations, this,
                                              ros::TransportHints().tcpNoDelay()));
  }
  outcome_sub_ = nh_.subscribe(settings_.outcome_topic, 100, &MemoryServer::onOutcome, this);
  services_.push_back(pnh_.advertiseService("snapshot", &MemoryServer::onSnapshot, this));
  services_.push_back(pnh_.advertiseService("reset", &MemoryServer::onReset, this));
  services_.push_back(pnh_.advertiseService("apply_outcome", &MemoryServer::onApplyOutcome, this));
  services_.push_back(pnh_.advertiseService("mark_assigned", &MemoryServer::onMarkAssigned, this));
  services_.push_back(
      pnh_.advertiseService("load_static_memory", &MemoryServer::onLoadStaticMemory, this));

  records_timer_ = nh_.createTimer(ros::Duration(1.0 / settings_.records_max_rate),
                                   &MemoryServer::publishRecordsIfDirty, this);
  markers_timer_ = nh_.createTimer(ros::Duration(1.0 / settings_.marker_rate),
                                   &MemoryServer::publishMarkersIfDirty, this);
  diagnostics_.setHardwareID("adm_memory");
  diagnostics_.add("memory", this, &MemoryServer::fillDiagnostics);
  diagnostics_timer_ = nh_.createTimer(ros::Duration(1.0),
                                       [this](const ros::TimerEvent&) { diagnostics_.update(); });
  ROS_INFO_STREAM_NAMED("memory", "memory_server ready: " << memory_->records().size()
                                                          << " records, listening on "
                                                          << settings_.observation_topics.size()
                                                          << " observation topics");
}

bool MemoryServer::readParameters() {
  pnh_.param("association_radius", config_.association_radius, config_.association_radius);
  pnh_.param("decay_horizon", config_.decay_horizon, config_.decay_horizon);
  pnh_.param("acceptance_threshold", config_.acceptance_threshold, config_.acceptance_threshold);
  pnh_.param("verified_threshold", config_.verified_threshold, config_.verified_threshold);
  pnh_.param("pose_tolerance", config_.pose_tolerance, config_.pose_tolerance);
  pnh_.param("confidence_tolerance", config_.confidence_tolerance, config_.confidence_tolerance);
  pnh_.param("prune_threshold", config_.prune_threshold, config_.prune_threshold);
  pnh_.param("station_radius", config_.station_radius, config_.station_radius);
  pnh_.param("initial_scan", config_.initial_scan, config_.initial_scan);
  pnh_.param("keep_reports_apart", config_.keep_reports_apart, config_.keep_reports_apart);
  int max_candidates = static_cast<int>(config_.max_candidates);
  pnh_.param("max_candidates", max_candidates, max_candidates);
  config_.max_candidates = static_cast<std::size_t>(std::max(0, max_candidates));
  pnh_.param("max_stamp_future", config_.max_stamp_future, config_.max_stamp_future);
  pnh_.param("max_stamp_age", config_.max_stamp_age, config_.max_stamp_age);

  bool ok = true;
  XmlRpc::XmlRpcValue sources;
  if (pnh_.getParam("sources", sources)) {
    if (sources.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
      ROS_ERROR_NAMED("memory", "Parameter `sources` must map source names to {weight, remote}.");
      return false;
    }
    config_.sources.clear();
    for (auto& [name, value] : sources) {
      SourceConfig source;
      if (value.getType() != XmlRpc::XmlRpcValue::TypeStruct || !value.hasMember("weight")) {
        ROS_ERROR_STREAM_NAMED("memory", "Source `" << name << "` needs a weight.");
        ok = false;
        continue;
      }
      source.weight = static_cast<double>(value["weight"]);
      source.remote = value.hasMember("remote") ? static_cast<bool>(value["remote"]) : true;
      config_.sources[name] = source;
    }
  }
  // Which skills advance a status is the skills file's (their `effect`), read here too.
  std::string skills_file;
  if (pnh_.getParam("skills_file", skills_file)) {
    try {
      config_.status_skills = loadStatusSkills(skills_file);
    } catch (const MemoryError& e) {
      ROS_ERROR_STREAM_NAMED("memory", e.what());
      ok = false;
    }
  }

  pnh_.param("map_frame", settings_.map_frame, settings_.map_frame);
  pnh_.param("tf_timeout", settings_.tf_timeout, settings_.tf_timeout);
  pnh_.param("max_transform_lag", settings_.max_transform_lag, settings_.max_transform_lag);
  pnh_.param("queue_size", settings_.queue_size, settings_.queue_size);
  int max_array = static_cast<int>(settings_.max_array_size);
  pnh_.param("max_array_size", max_array, max_array);
  settings_.max_array_size = static_cast<std::size_t>(std::max(1, max_array));
  if (!pnh_.getParam("observation_topics", settings_.observation_topics) ||
      settings_.observation_topics.empty()) {
    ROS_ERROR_NAMED("memory", "Could not read parameter `observation_topics` (a list of topics).");
    ok = false;
  }
  pnh_.param("outcome_topic", settings_.outcome_topic, settings_.outcome_topic);
  pnh_.param("records_max_rate", settings_.records_max_rate, settings_.records_max_rate);
  pnh_.param("marker_rate", settings_.marker_rate, settings_.marker_rate);
  pnh_.param("journal_path", settings_.journal_path, settings_.journal_path);
  pnh_.param("resume", settings_.resume, settings_.resume);
  std::string durability = toString(settings_.durability);
  pnh_.param("journal_durability", durability, durability);
  if (const auto parsed = durabilityFromString(durability)) {
    settings_.durability = *parsed;
  } else {
    ROS_ERROR_STREAM_NAMED("memory", "journal_durability must be none, group or per_entry, not `"
                                         << durability << "`.");
    ok = false;
  }
  pnh_.param("group_commit_interval", settings_.group_commit_interval,
             settings_.group_commit_interval);
  if (!(settings_.group_commit_interval > 0.0)) {
    ROS_ERROR_NAMED("memory", "group_commit_interval must be > 0 seconds.");
    ok = false;
  }
  int max_entities = static_cast<int>(config_.max_entities);
  pnh_.param("max_entities", max_entities, max_entities);
  config_.max_entities = static_cast<std::size_t>(std::max(0, max_entities));
  int compact_every = static_cast<int>(settings_.compact_every);
  pnh_.param("journal_compact_every", compact_every, compact_every);
  settings_.compact_every = static_cast<std::uint64_t>(std::max(0, compact_every));
  pnh_.param("mission_id", settings_.mission_id, settings_.mission_id);
  if (settings_.mission_id.empty()) {
    // Without an id from the launch file, every start is a mission of its own.
    settings_.mission_id = "mission-" +
                           std::to_string(static_cast<long long>(ros::WallTime::now().toSec())) +
                           "-" + std::to_string(static_cast<long long>(getpid()));
  }
  pnh_.param("static_memory", settings_.static_memory_path, settings_.static_memory_path);

  if (settings_.map_frame.empty()) {
    ROS_ERROR_NAMED("memory", "Parameter `map_frame` must not be empty.");
    ok = false;
  }
  if (!(settings_.tf_timeout >= 0.0 && settings_.records_max_rate > 0.0 &&
        settings_.marker_rate > 0.0)) {
    ROS_ERROR_NAMED("memory", "tf_timeout must be >= 0 and records_max_rate, marker_rate > 0.");
    ok = false;
  }
  for (const auto& problem : config_.problems()) {
    ROS_ERROR_STREAM_NAMED("memory", "Memory parameter problem: " << problem);
    ok = false;
  }
  return ok;
}

void MemoryServer::restoreJournal() {
  if (settings_.journal_path.empty()) return;
  file_journal_ = std::make_unique<MissionJournal>(
      settings_.journal_path, settings_.mission_id, settings_.resume, settings_.compact_every,
      *memory_, settings_.durability, settings_.group_commit_interval);
  if (settings_.durability == Durability::kGroup) {
    sync_timer_ = nh_.createWallTimer(ros::WallDuration(settings_.group_commit_interval),
                                      [this](const ros::WallTimerEvent&) {
                                        std::lock_guard<std::mutex> lock(mutex_);
                                        syncJournal();
                                      });
  }
  const MissionRestore& restored = file_journal_->restored();
  settings_.mission_id = restored.mission;
  if (!restored.rotated_to.empty()) {
    ROS_INFO_STREAM_NAMED("memory", "New mission " << restored.mission
                                                   << ": the previous mission's journal is kept in "
                                                   << restored.rotated_to);
  }
  if (restored.dropped_torn_tail) {
    ROS_WARN_STREAM_NAMED("memory", "Journal " << settings_.journal_path
                                               << ": dropped a torn last line from a crash.");
  }
  journal_guard_ = std::make_unique<JournalGuard>(*file_journal_, journal_error_);
  memory_->setJournal(journal_guard_.get());
  ROS_INFO_STREAM_NAMED("memory", "Mission " << restored.mission << " (" << toString(restored.start)
                                             << "): snapshot at seq " << restored.snapshot_seq
                                             << " and " << restored.replayed
                                             << " journal entries restored ("
                                             << memory_->records().size() << " records) from "
                                             << settings_.journal_path);
}

std::optional<Rejection> MemoryServer::toMap(const adm::Observation& obs, geometry_msgs::Point& out,
                                             std::string& detail,
                                             TransformCache& transforms) const {
  // roscpp sends any bytes; the journal and every consumer need UTF-8.
  for (const std::string* text :
       {&obs.class_name, &obs.source, &obs.sensor_id, &obs.pose.header.frame_id}) {
    if (!isValidUtf8(*text)) return Rejection::kInvalidUtf8;
  }
  const std::string& frame = obs.pose.header.frame_id;
  if (frame.empty()) return Rejection::kEmptyFrame;
  if (frame == settings_.map_frame) {
    out = obs.pose.pose.position;
    return std::nullopt;
  }
  if (!tf_buffer_._frameExists(frame)) return Rejection::kUnknownFrame;
  // One lookup per (frame, stamp) in an array, and no wait at all for a frame whose newest
  // transform is already older than the stamp by more than max_transform_lag: waiting
  // tf_timeout for each of 256 such observations would hold a spinner thread for seconds.
  const ros::Time stamp = obs.pose.header.stamp;
  auto cached = transforms.find({frame, stamp});
  if (cached == transforms.end()) {
    TransformLookup lookup;
    const ros::Duration wait(tf_buffer_.canTransform(settings_.map_frame, frame, stamp) ||
                                     staleFrame(frame, stamp, lookup.detail)
                                 ? 0.0
                                 : settings_.tf_timeout);
    if (lookup.detail.empty() &&
        tf_buffer_.canTransform(settings_.map_frame, frame, stamp, wait, &lookup.detail)) {
      try {
        lookup.transform = tf_buffer_.lookupTransform(settings_.map_frame, frame, stamp);
        lookup.ok = true;
      } catch (const tf2::TransformException& e) {
        lookup.detail = e.what();
      }
    }
    cached = transforms.emplace(std::make_pair(frame, stamp), lookup).first;
  }
  if (!cached->second.ok) {
    detail = cached->second.detail;
    return Rejection::kTransformUnavailable;
  }
  geometry_msgs::Pose in_map;
  tf2::doTransform(obs.pose.pose, in_map, cached->second.transform);
  out = in_map.position;
  return std::nullopt;
}

bool MemoryServer::staleFrame(const std::string& frame, const ros::Time& stamp,
                              std::string& detail) const {
  try {
    const auto newest = tf_buffer_.lookupTransform(settings_.map_frame, frame, ros::Time(0));
    const double lag = (stamp - newest.header.stamp).toSec();
    if (newest.header.stamp.isZero() || lag <= settings_.max_transform_lag) return false;
    detail = "stale: the newest transform " + settings_.map_frame + " -> " + frame + " is " +
             std::to_string(lag) + " s older than the observation";
    return true;
  } catch (const tf2::TransformException&) {
    return false;  // not connected yet: worth the short wait
  }
}

void MemoryServer::onObservations(const ros::MessageEvent<adm::ObservationArray const>& event) {
  const adm::ObservationArray::ConstPtr& msg = event.getConstMessage();
  const ros::Time evidence_stamp = msg->header.stamp;
  {
    // The subscriber queue drops the oldest message when it is full; the publisher's seq
    // shows each one that never reached us.
    std::lock_guard<std::mutex> lock(mutex_);
    ++observation_messages_;
    const std::string publisher =
        event.getPublisherName() + " " + event.getConnectionHeader()["topic"];
    auto& last = last_seq_[publisher];
    const std::uint64_t lost = seqGap(last, msg->header.seq);
    last = msg->header.seq;
    if (lost > 0) {
      dropped_messages_ += lost;
      ROS_WARN_STREAM_THROTTLE_NAMED(5.0, "memory",
                                     lost << " observation messages from " << publisher
                                          << " were dropped before memory_server");
    }
  }
  if (msg->observations.size() > settings_.max_array_size) {
    std::lock_guard<std::mutex> lock(mutex_);
    memory_->recordExternalRejection(
        {Rejection::kOversizedArray, std::to_string(msg->observations.size()) +
                                         " observations, limit " +
                                         std::to_string(settings_.max_array_size)},
        ros::Time::now().toSec());
    ROS_WARN_STREAM_THROTTLE_NAMED(5.0, "memory",
                                   "Rejected an ObservationArray of "
                                       << msg->observations.size() << " (max_array_size "
                                       << settings_.max_array_size << ")");
    return;
  }
  // Transforms may wait for TF; do them before taking the lock.
  struct Converted {
    std::optional<Rejection> rejection;
    geometry_msgs::Point position;
    std::string detail;
  };
  std::vector<Converted> converted(msg->observations.size());
  TransformCache transforms;
  for (std::size_t i = 0; i < msg->observations.size(); ++i) {
    converted[i].rejection =
        toMap(msg->observations[i], converted[i].position, converted[i].detail, transforms);
  }

  std::lock_guard<std::mutex> lock(mutex_);
  const double now = ros::Time::now().toSec();
  ChangeSet changes;
  for (std::size_t i = 0; i < msg->observations.size(); ++i) {
    const adm::Observation& obs = msg->observations[i];
    if (converted[i].rejection) {
      std::string detail = conv::describe(obs);
      if (!converted[i].detail.empty()) detail += ": " + converted[i].detail;
      memory_->recordExternalRejection({*converted[i].rejection, detail}, now);
      ROS_WARN_STREAM_THROTTLE_NAMED(
          5.0, "memory",
          "Rejected observation (" << toString(*converted[i].rejection) << "): " << detail);
      continue;
    }
    const UpdateResult result =
        memory_->observe(conv::fromMessage(obs, converted[i].position), now);
    if (!result.accepted) {
      ROS_DEBUG_STREAM_NAMED("memory", "Rejected observation (" << toString(*result.rejection)
                                                                << "): " << conv::describe(obs));
    }
    changes.insert(changes.end(), result.changes.begin(), result.changes.end());
  }
  publishChanges(changes, evidence_stamp);
}

void MemoryServer::onOutcome(const adm::SkillOutcome::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  applyOutcome(*msg);
}

bool MemoryServer::onApplyOutcome(adm::ApplyOutcome::Request& req,
                                  adm::ApplyOutcome::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  const UpdateResult result = applyOutcome(req.outcome);
  res.accepted = result.accepted;
  res.reason = result.accepted ? "" : toString(*result.rejection);
  for (const auto& change : result.changes) {
    if (res.changed_entities.empty() || res.changed_entities.back() != change.entity) {
      res.changed_entities.push_back(change.entity);
    }
  }
  res.records = conv::changedRecords(result.changes, *memory_);
  return true;
}

UpdateResult MemoryServer::applyOutcome(const adm::SkillOutcome& msg) {
  const ros::Time now = ros::Time::now();
  const ros::Time stamp = msg.stamp.isZero() ? now : msg.stamp;
  for (const std::string* text : {&msg.skill, &msg.station_id, &msg.reason}) {
    if (isValidUtf8(*text)) continue;
    memory_->recordExternalRejection(
        {Rejection::kInvalidUtf8, "outcome of skill '" + escapeInvalidUtf8(msg.skill) +
                                      "' station '" + escapeInvalidUtf8(msg.station_id) +
                                      "' reason '" + escapeInvalidUtf8(msg.reason) + "'"},
        now.toSec());
    ROS_WARN_STREAM_NAMED("memory", "Rejected outcome (invalid_utf8) for entity " << msg.entity_id);
    UpdateResult refused;
    refused.rejection = Rejection::kInvalidUtf8;
    return refused;
  }
  // An outcome is acknowledged only once the journal holds it on disk; if it cannot, memory
  // goes back to where it was and the outcome is refused.
  const std::string before = journal_guard_ ? memory_->stateJson() : std::string();
  const std::uint64_t failures = journal_guard_ ? journal_guard_->failures() : 0;
  UpdateResult result = memory_->applyOutcome(conv::fromMessage(msg, stamp.toSec()), now.toSec());
  if (journal_guard_ && result.accepted) {
    bool durable = journal_guard_->failures() == failures;
    if (durable) durable = syncJournal();
    if (!durable) {
      if (journal_guard_->failures() != failures) memory_->restoreState(before);
      ++outcomes_not_journaled_;
      ROS_ERROR_STREAM_NAMED("memory", "Refused outcome of "
                                           << msg.skill << " for entity " << msg.entity_id
                                           << ": the journal cannot record it (" << journal_error_
                                           << ")");
      UpdateResult refused;
      refused.rejection = Rejection::kJournalUnavailable;
      refused.entity = result.entity;
      return refused;
    }
  }
  if (!result.accepted) {
    ROS_WARN_STREAM_NAMED("memory", "Rejected outcome of " << msg.skill << " for entity "
                                                           << msg.entity_id << ": "
                                                           << toString(*result.rejection));
  }
  publishChanges(result.changes, stamp);
  return result;
}

bool MemoryServer::syncJournal() {
  if (!file_journal_) return true;
  try {
    file_journal_->sync();
    return true;
  } catch (const MemoryError& e) {
    journal_error_ = e.what();
    ROS_ERROR_STREAM_THROTTLE_NAMED(5.0, "memory", e.what());
    return false;
  }
}

void MemoryServer::publishChanges(const ChangeSet& changes, const ros::Time& evidence_stamp) {
  if (changes.empty()) return;
  changes_pub_.publish(
      conv::toMessage(changes, *memory_, ++change_seq_, evidence_stamp, ros::Time::now()));
  records_dirty_ = markers_dirty_ = true;
}

bool MemoryServer::onSnapshot(adm::GetSnapshot::Request&, adm::GetSnapshot::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  res.snapshot = conv::toMessage(*memory_, settings_.map_frame, ros::Time::now());
  res.snapshot.change_seq = change_seq_;
  ++snapshots_served_;
  return true;
}

bool MemoryServer::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::size_t forgotten = memory_->records().size();
  memory_->reset(ros::Time::now().toSec());
  records_dirty_ = markers_dirty_ = true;
  res.success = true;
  res.message = "forgot " + std::to_string(forgotten) + " entities";
  ROS_INFO_STREAM_NAMED("memory", "Reset: " << res.message);
  return true;
}

bool MemoryServer::onMarkAssigned(adm::MarkAssigned::Request& req,
                                  adm::MarkAssigned::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  const ros::Time now = ros::Time::now();
  ChangeSet changes;
  std::ostringstream reasons;
  for (const EntityId id : req.entity_ids) {
    const UpdateResult result = memory_->assign({id, static_cast<bool>(req.assigned)}, now.toSec());
    if (!result.accepted) {
      res.rejected_ids.push_back(id);
      reasons << " #" << id << ": " << toString(*result.rejection) << ';';
    }
    changes.insert(changes.end(), result.changes.begin(), result.changes.end());
  }
  publishChanges(changes, now);
  res.success = res.rejected_ids.empty();
  res.message = res.success ? "ok" : "rejected" + reasons.str();
  return true;
}

bool MemoryServer::onLoadStaticMemory(adm::LoadStaticMemory::Request& req,
                                      adm::LoadStaticMemory::Response& res) {
  StaticMemory statics;
  try {
    statics = loadStaticMemory(req.path);
  } catch (const MemoryError& e) {
    res.success = false;
    res.message = e.what();
    ROS_ERROR_STREAM_NAMED("memory", "load_static_memory refused: " << e.what());
    return true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  res.num_classes = static_cast<std::uint32_t>(statics.classes().size());
  res.num_stations = static_cast<std::uint32_t>(statics.stations().size());
  memory_->setStaticMemory(std::move(statics), ros::Time::now().toSec());
  markers_dirty_ = true;
  res.success = true;
  res.message = "loaded " + req.path;
  return true;
}

void MemoryServer::publishRecordsIfDirty(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!records_dirty_) return;
  adm::MemorySnapshot records = conv::toMessage(*memory_, settings_.map_frame, ros::Time::now());
  records.change_seq = change_seq_;
  records_pub_.publish(records);
  records_dirty_ = false;
}

void MemoryServer::publishMarkersIfDirty(const ros::TimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!markers_dirty_) return;
  markers_pub_.publish(markers_.build(*memory_, settings_.map_frame, ros::Time::now()));
  markers_dirty_ = false;
}

void MemoryServer::fillDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Counters& counters = memory_->counters();
  if (!journal_error_.empty()) {
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "journal failed: " + journal_error_);
  } else if (dropped_messages_ > dropped_reported_) {
    status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                    "%llu observation messages dropped before memory_server",
                    static_cast<unsigned long long>(dropped_messages_ - dropped_reported_));
  } else if (memory_->staticMemory().classes().empty()) {
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no static memory loaded");
  } else {
    status.summaryf(diagnostic_msgs::DiagnosticStatus::OK, "%zu entities",
                    memory_->records().size());
  }
  status.add("entities", memory_->records().size());
  status.add("observation messages", observation_messages_);
  status.add("dropped messages", dropped_messages_);
  status.add("accepted", counters.accepted);
  status.add("rejected", counters.rejected);
  for (const auto& [reason, count] : counters.rejected_by_reason) {
    status.add("rejected/" + reason, count);
  }
  status.add("journal entries", memory_->seq());
  status.add("journal path", settings_.journal_path.empty() ? "(none)" : settings_.journal_path);
  status.add("mission", settings_.mission_id);
  status.add("journal durability", toString(settings_.durability));
  status.add("outcomes refused for the journal", outcomes_not_journaled_);
  status.add("journal compactions", file_journal_ ? file_journal_->compactions() : 0);
  status.add("change sets published", change_seq_);
  status.add("snapshots served", snapshots_served_);
  dropped_reported_ = dropped_messages_;
}

}  // namespace adm::memory
