#pragma once
// The team and learner populations as two arenas indexed by integer ids. A slot freed by deletion is
// reused lowest-first, so ids depend only on the sequence of operations (deterministic).

#include <set>
#include <string>
#include <vector>

#include "tpg/graph/genome.hpp"

namespace tpg {

/// Ids are below 2^20 (docs/files.md): a population never holds more than 1,048,576 teams or learners
/// at once (the thesis's largest holds a few thousand). The arenas are sized by the largest id, so a
/// tiny file naming ids near the limit still costs about 0.4 GB and 2 s to load (at 2^26: 10 GB, 65 s).
inline constexpr std::uint32_t kMaxFileId = 1u << 20;

class Graph {
 public:
  // --- access
  bool team_alive(TeamId t) const { return t < team_alive_.size() && team_alive_[t]; }
  bool learner_alive(LearnerId l) const { return l < learner_alive_.size() && learner_alive_[l]; }
  const Team& team(TeamId t) const { return teams_[t]; }
  Team& team(TeamId t) { return teams_[t]; }
  const Learner& learner(LearnerId l) const { return learners_[l]; }
  Learner& learner(LearnerId l) { return learners_[l]; }
  std::size_t team_capacity() const { return teams_.size(); }
  std::size_t learner_capacity() const { return learners_.size(); }

  /// Live team / learner ids, ascending.
  std::vector<TeamId> team_ids() const;
  std::vector<LearnerId> learner_ids() const;
  /// Root teams (referenced by no learner, not external), ascending id.
  std::vector<TeamId> roots() const;
  bool is_root(TeamId t) const { return team_alive(t) && teams_[t].in_refs == 0 && !teams_[t].external; }
  std::size_t num_teams() const { return num_teams_; }
  /// Number of root teams, kept up to date by every operation (O(1)).
  std::size_t num_roots() const { return num_roots_; }
  /// Marks a team as an injected external target (not a root) or back.
  void set_external(TeamId t, bool external);
  std::size_t num_learners() const { return num_learners_; }

  // --- construction (keep reference counts consistent)
  /// Adds a learner that is not yet in any team; a team pointer counts toward the target's in_refs.
  LearnerId add_learner(Learner learner);
  /// Adds a team; its learners' ref_count are incremented. Set `external` before adding, or use
  /// set_external() afterwards (the root count depends on it).
  TeamId add_team(Team team);
  /// Appends / inserts / removes a learner in a team, updating ref counts. Removing the last
  /// reference to a learner deletes it (and releases its team pointer).
  void team_push_learner(TeamId t, LearnerId l);
  void team_remove_learner_at(TeamId t, std::size_t position);
  void team_replace_learner_at(TeamId t, std::size_t position, LearnerId l);
  /// Changes a learner's action to a team pointer / atomic / program, keeping in_refs consistent.
  void set_learner_team(LearnerId l, TeamId target);
  void clear_learner_team(LearnerId l);
  /// Deletes a team: its learners lose a reference, those left with none are deleted; teams that
  /// lose their last incoming pointer become roots again (thesis 2.6.1).
  void remove_team(TeamId t);

  /// GP populations store each agent as a one-learner team with no bid program (invariants adapt).
  void set_gp(bool gp) { gp_ = gp; }
  bool gp() const { return gp_; }

  std::uint64_t next_uid() { return ++uid_counter_; }
  std::uint64_t uid_counter() const { return uid_counter_; }
  void set_uid_counter(std::uint64_t c) { uid_counter_ = c; }

  /// Recomputes every derived count and checks the invariants (live ids only, counts consistent,
  /// every team has an atomic learner, no self pointers, acyclic). Returns "" or the first violation.
  std::string check_invariants() const;

  /// Rebuilds ref_count / in_refs from scratch (after loading a file).
  void rebuild_counts();

  /// Places a team / learner at a given id (file loading); the slot must be free and the id below
  /// kMaxFileId (a corrupt file must not trigger a huge allocation).
  void place_team(TeamId id, Team team);
  void place_learner(LearnerId id, Learner learner);

 private:
  void release_learner(LearnerId l);
  void add_in_ref(TeamId t);
  void drop_in_ref(TeamId t);

  std::vector<Team> teams_;
  std::vector<bool> team_alive_;
  std::set<TeamId> free_teams_;
  std::vector<Learner> learners_;
  std::vector<bool> learner_alive_;
  std::set<LearnerId> free_learners_;
  std::size_t num_teams_ = 0;
  std::size_t num_learners_ = 0;
  std::size_t num_roots_ = 0;
  std::uint64_t uid_counter_ = 0;
  bool gp_ = false;
};

/// Teams reachable from `root` and their learners, each listed once: root first, then in the order a
/// depth-first search discovers them (a team is listed when first found as a pointer target).
void reachable(const Graph& g, TeamId root, std::vector<TeamId>& teams, std::vector<LearnerId>& learners);

}  // namespace tpg
