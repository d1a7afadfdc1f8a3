#pragma once
// The execution tracer: records, per decision, the visited teams, the bids, the winner at each team
// and the action programs run. Used through the same decide<Tracer>() as the untraced path, so
// tracing costs nothing when off (NullTracer). Indices are the Policy's local indices.

#include <cstdint>
#include <vector>

namespace tpg {

struct RecordingTracer {
  static constexpr bool kEnabled = true;
  struct Bid {
    std::uint32_t learner;
    double value;
    bool operator==(const Bid&) const = default;
  };
  struct Win {
    std::uint32_t team;
    std::uint32_t learner;
    bool operator==(const Win&) const = default;
  };
  // Flat event lists; decision k's events start at the k-th entry of the *_begin vectors.
  std::vector<std::uint32_t> visits, visits_begin;
  std::vector<Bid> bids;
  std::vector<std::uint32_t> bids_begin;
  std::vector<Win> wins;
  std::vector<std::uint32_t> wins_begin;
  std::vector<std::uint32_t> programs, programs_begin;

  void begin_decision() {
    visits_begin.push_back(static_cast<std::uint32_t>(visits.size()));
    bids_begin.push_back(static_cast<std::uint32_t>(bids.size()));
    wins_begin.push_back(static_cast<std::uint32_t>(wins.size()));
    programs_begin.push_back(static_cast<std::uint32_t>(programs.size()));
  }
  void visit(std::uint32_t team) { visits.push_back(team); }
  void bid(std::uint32_t learner, double value) { bids.push_back({learner, value}); }
  void win(std::uint32_t team, std::uint32_t learner) { wins.push_back({team, learner}); }
  void action_program(std::uint32_t learner) { programs.push_back(learner); }
  std::size_t decisions() const { return visits_begin.size(); }
  bool operator==(const RecordingTracer&) const = default;
};

}  // namespace tpg
