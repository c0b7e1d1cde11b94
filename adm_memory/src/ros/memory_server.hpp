#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <adm/ApplyOutcome.h>
#include <adm/GetSnapshot.h>
#include <adm/LoadStaticMemory.h>
#include <adm/MarkAssigned.h>
#include <adm/ObservationArray.h>
#include <adm/SkillOutcome.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "adm/memory/dynamic_memory.hpp"
#include "adm/memory/mission_journal.hpp"
#include "marker_builder.hpp"

namespace adm::memory {

/// ROS front of the dynamic memory: takes observation arrays and skill outcomes, brings
/// observations to the map frame with tf2, and publishes records, change sets, markers and
/// diagnostics. All memory access goes through one mutex.
class MemoryServer {
 public:
  /// Reads parameters, restores the journal and starts all interfaces. Throws MemoryError
  /// when a parameter or the journal is unusable.
  MemoryServer(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  struct Settings {
    std::string map_frame = "map";
    double tf_timeout = 0.05;
    /// A frame whose newest transform is this much older than an observation is stale:
    /// rejected at once instead of after tf_timeout.
    double max_transform_lag = 0.5;
    int queue_size = 1000;  ///< per observation topic
    std::size_t max_array_size = 256;
    std::vector<std::string> observation_topics;
    std::string outcome_topic = "skill_outcomes";
    double records_max_rate = 20.0;
    double marker_rate = 2.0;
    std::string journal_path;
    std::string mission_id;               ///< journal entries belong to this mission
    bool resume = false;                  ///< continue the journal's mission whatever its id
    std::uint64_t compact_every = 10000;  ///< journal entries between snapshots (0: never)
    Durability durability = Durability::kGroup;
    double group_commit_interval = 0.05;  ///< seconds an entry may wait for its sync
    std::string static_memory_path;
  };

  /// Writes to the file journal; a failed write is reported, never thrown into a callback.
  class JournalGuard : public JournalSink {
   public:
    JournalGuard(JournalSink& file, std::string& error) : file_(file), error_(error) {}
    void append(const JournalEntry& entry) override;
    std::uint64_t failures() const { return failures_; }

   private:
    std::uint64_t failures_ = 0;
    JournalSink& file_;
    std::string& error_;
  };

  bool readParameters();
  void restoreJournal();
  void onObservations(const ros::MessageEvent<adm::ObservationArray const>& event);
  void onOutcome(const adm::SkillOutcome::ConstPtr& msg);
  bool onApplyOutcome(adm::ApplyOutcome::Request& req, adm::ApplyOutcome::Response& res);
  /// Apply an outcome and publish its change set (caller holds the mutex).
  UpdateResult applyOutcome(const adm::SkillOutcome& msg);
  bool onSnapshot(adm::GetSnapshot::Request& req, adm::GetSnapshot::Response& res);
  bool onReset(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool onMarkAssigned(adm::MarkAssigned::Request& req, adm::MarkAssigned::Response& res);
  bool onLoadStaticMemory(adm::LoadStaticMemory::Request& req,
                          adm::LoadStaticMemory::Response& res);
  void publishRecordsIfDirty(const ros::TimerEvent& event);
  void publishMarkersIfDirty(const ros::TimerEvent& event);
  void fillDiagnostics(diagnostic_updater::DiagnosticStatusWrapper& status);

  /// One transform lookup of an observation array, by (frame, stamp).
  struct TransformLookup {
    bool ok = false;
    geometry_msgs::TransformStamped transform;
    std::string detail;
  };
  using TransformCache = std::map<std::pair<std::string, ros::Time>, TransformLookup>;
  /// Bring one observation to the map frame, or say why not. Takes no lock.
  std::optional<Rejection> toMap(const adm::Observation& obs, geometry_msgs::Point& out,
                                 std::string& detail, TransformCache& transforms) const;
  /// Whether frame's newest transform is older than stamp by more than max_transform_lag.
  bool staleFrame(const std::string& frame, const ros::Time& stamp, std::string& detail) const;
  /// Sync the journal; false (and the error in diagnostics) when it failed. Caller holds the
  /// mutex.
  bool syncJournal();
  /// Publish a change set (caller holds the mutex).
  void publishChanges(const ChangeSet& changes, const ros::Time& evidence_stamp);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  Settings settings_;
  MemoryConfig config_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;

  std::mutex mutex_;  // guards everything below
  std::unique_ptr<DynamicMemory> memory_;
  std::unique_ptr<MissionJournal> file_journal_;
  std::unique_ptr<JournalGuard> journal_guard_;
  std::string journal_error_;
  std::uint64_t outcomes_not_journaled_ = 0;
  std::uint64_t observation_messages_ = 0;
  std::uint64_t dropped_messages_ = 0;  ///< seq gaps, summed over publishers
  std::uint64_t dropped_reported_ = 0;  ///< what the last diagnostics said
  std::map<std::string, std::optional<std::uint32_t>> last_seq_;  ///< by publisher and topic
  ros::WallTimer sync_timer_;
  std::uint64_t change_seq_ = 0;
  std::uint64_t snapshots_served_ = 0;  ///< ~snapshot calls answered
  bool records_dirty_ = true;
  bool markers_dirty_ = true;
  MarkerBuilder markers_;

  std::vector<ros::Subscriber> observation_subs_;
  ros::Subscriber outcome_sub_;
  ros::Publisher records_pub_;
  ros::Publisher changes_pub_;
  ros::Publisher markers_pub_;
  std::vector<ros::ServiceServer> services_;
  ros::Timer records_timer_;
  ros::Timer markers_timer_;
  ros::Timer diagnostics_timer_;
  diagnostic_updater::Updater diagnostics_;
};

}  // namespace adm::memory
