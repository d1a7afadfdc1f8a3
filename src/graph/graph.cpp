#include "tpg/graph/graph.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cassert>
#include <stdexcept>

namespace tpg {
namespace {
template <class T>
std::uint32_t take_slot(std::vector<T>& items, std::vector<bool>& alive, std::set<std::uint32_t>& free) {
  if (!free.empty()) {
    const std::uint32_t id = *free.begin();
    free.erase(free.begin());
    alive[id] = true;
    return id;
  }
  // The same bound as a file's ids (kMaxFileId), so that every population written can be read back.
  if (items.size() >= kMaxFileId)
    throw std::length_error(fmt::format("the population would exceed {} teams or learners (kMaxFileId)", kMaxFileId));
  items.emplace_back();
  alive.push_back(true);
  return static_cast<std::uint32_t>(items.size() - 1);
}
}  // namespace

std::vector<TeamId> Graph::team_ids() const {
  std::vector<TeamId> ids;
  ids.reserve(num_teams_);
  for (TeamId t = 0; t < teams_.size(); ++t)
    if (team_alive_[t]) ids.push_back(t);
  return ids;
}

std::vector<LearnerId> Graph::learner_ids() const {
  std::vector<LearnerId> ids;
  ids.reserve(num_learners_);
  for (LearnerId l = 0; l < learners_.size(); ++l)
    if (learner_alive_[l]) ids.push_back(l);
  return ids;
}

std::vector<TeamId> Graph::roots() const {
  std::vector<TeamId> ids;
  for (TeamId t = 0; t < teams_.size(); ++t)
    if (is_root(t)) ids.push_back(t);
  return ids;
}

LearnerId Graph::add_learner(Learner learner) {
  const LearnerId id = take_slot(learners_, learner_alive_, free_learners_);
  learner.ref_count = 0;
  if (learner.action_type == ActionType::kTeam) {
    assert(team_alive(learner.team));
    add_in_ref(learner.team);
  }
  learners_[id] = std::move(learner);
  ++num_learners_;
  return id;
}

TeamId Graph::add_team(Team team) {
  const TeamId id = take_slot(teams_, team_alive_, free_teams_);
  team.in_refs = 0;
  for (LearnerId l : team.learners) ++learners_[l].ref_count;
  num_roots_ += !team.external;
  teams_[id] = std::move(team);
  ++num_teams_;
  return id;
}

void Graph::team_push_learner(TeamId t, LearnerId l) {
  teams_[t].learners.push_back(l);
  ++learners_[l].ref_count;
}

void Graph::team_remove_learner_at(TeamId t, std::size_t position) {
  auto& ls = teams_[t].learners;
  const LearnerId l = ls[position];
  ls.erase(ls.begin() + static_cast<std::ptrdiff_t>(position));
  release_learner(l);
}

void Graph::team_replace_learner_at(TeamId t, std::size_t position, LearnerId l) {
  auto& ls = teams_[t].learners;
  const LearnerId old = ls[position];
  ls[position] = l;
  ++learners_[l].ref_count;
  release_learner(old);
}

void Graph::set_learner_team(LearnerId l, TeamId target) {
  Learner& L = learners_[l];
  clear_learner_team(l);
  L.action_type = ActionType::kTeam;
  L.team = target;
  add_in_ref(target);
}

void Graph::clear_learner_team(LearnerId l) {
  Learner& L = learners_[l];
  if (L.action_type == ActionType::kTeam) {
    drop_in_ref(L.team);
    L.team = kNoId;
  }
}

void Graph::release_learner(LearnerId l) {
  Learner& L = learners_[l];
  assert(L.ref_count > 0);
  if (--L.ref_count > 0) return;
  clear_learner_team(l);
  L = Learner{};
  learner_alive_[l] = false;
  free_learners_.insert(l);
  --num_learners_;
}

void Graph::add_in_ref(TeamId t) {
  if (teams_[t].in_refs++ == 0 && !teams_[t].external) --num_roots_;
}

void Graph::drop_in_ref(TeamId t) {
  if (--teams_[t].in_refs == 0 && !teams_[t].external) ++num_roots_;  // an orphan becomes a root again
}

void Graph::set_external(TeamId t, bool external) {
  if (teams_[t].external == external) return;
  if (teams_[t].in_refs == 0) num_roots_ += external ? -1 : 1;
  teams_[t].external = external;
}

void Graph::remove_team(TeamId t) {
  assert(team_alive(t));
  num_roots_ -= is_root(t);
  std::vector<LearnerId> ls = std::move(teams_[t].learners);
  teams_[t] = Team{};
  team_alive_[t] = false;
  free_teams_.insert(t);
  --num_teams_;
  for (LearnerId l : ls) release_learner(l);
}

namespace {
// Puts `item` into slot `id` of an arena (file loading), growing it and keeping the free list exact.
template <class T>
void place_in_arena(std::vector<T>& items, std::vector<bool>& alive, std::set<std::uint32_t>& free, std::uint32_t id,
                    T item, const char* what) {
  if (id >= kMaxFileId)
    throw std::invalid_argument(fmt::format("{} id {} is out of range (max {})", what, id, kMaxFileId - 1));
  if (id >= items.size()) {
    for (auto k = static_cast<std::uint32_t>(items.size()); k < id; ++k) free.insert(k);
    items.resize(id + 1);
    alive.resize(id + 1, false);
  } else if (alive[id]) {
    throw std::invalid_argument(fmt::format("{} id {} appears twice", what, id));
  } else {
    free.erase(id);
  }
  items[id] = std::move(item);
  alive[id] = true;
}
}  // namespace

void Graph::place_team(TeamId id, Team team) {
  place_in_arena(teams_, team_alive_, free_teams_, id, std::move(team), "team");
  ++num_teams_;
}

void Graph::place_learner(LearnerId id, Learner learner) {
  place_in_arena(learners_, learner_alive_, free_learners_, id, std::move(learner), "learner");
  ++num_learners_;
}

void Graph::rebuild_counts() {
  for (TeamId t = 0; t < teams_.size(); ++t) teams_[t].in_refs = 0;
  for (LearnerId l = 0; l < learners_.size(); ++l) learners_[l].ref_count = 0;
  for (TeamId t = 0; t < teams_.size(); ++t)
    if (team_alive_[t])
      for (LearnerId l : teams_[t].learners) ++learners_[l].ref_count;
  for (LearnerId l = 0; l < learners_.size(); ++l)
    if (learner_alive_[l] && learners_[l].action_type == ActionType::kTeam) ++teams_[learners_[l].team].in_refs;
  num_roots_ = 0;
  for (TeamId t = 0; t < teams_.size(); ++t) num_roots_ += is_root(t);
}

std::string Graph::check_invariants() const {
  std::vector<std::uint32_t> refs(learners_.size(), 0), in(teams_.size(), 0);
  // The last team each learner was seen in: a team's duplicates are found in one pass over its
  // learners (comparing each with those before it is 4.5 x 10^10 comparisons for a 300,000-learner team,
  // which hung every reader: issue 31).
  std::vector<TeamId> seen_in(learners_.size(), kNoId);
  for (TeamId t = 0; t < teams_.size(); ++t) {
    if (!team_alive_[t]) continue;
    const Team& T = teams_[t];
    if (T.learners.empty()) return fmt::format("team {} has no learners", t);
    bool atomic = false;
    for (std::size_t i = 0; i < T.learners.size(); ++i) {
      const LearnerId l = T.learners[i];
      if (!learner_alive(l)) return fmt::format("team {} holds deleted learner {}", t, l);
      if (seen_in[l] == t) return fmt::format("team {} holds learner {} twice", t, l);
      seen_in[l] = t;
      ++refs[l];
      const Learner& L = learners_[l];
      if (L.is_atomic()) atomic = true;
      if (L.action_type == ActionType::kTeam && L.team == t)
        return fmt::format("team {} has a learner pointing at itself", t);
    }
    if (!atomic) return fmt::format("team {} has no atomic learner", t);
  }
  for (LearnerId l = 0; l < learners_.size(); ++l) {
    if (!learner_alive_[l]) continue;
    const Learner& L = learners_[l];
    if (refs[l] == 0) return fmt::format("learner {} is in no team", l);
    if (refs[l] != L.ref_count)
      return fmt::format("learner {} ref_count {} but {} teams hold it", l, L.ref_count, refs[l]);
    if (L.action_type == ActionType::kTeam) {
      if (!team_alive(L.team)) return fmt::format("learner {} points at deleted team {}", l, L.team);
      ++in[L.team];
    }
    if (gp_ && (L.action_type != ActionType::kProgram || !L.bid.instructions.empty()))
      return fmt::format("GP learner {} must hold only an action program", l);
    if (!gp_ && L.bid.instructions.empty()) return fmt::format("learner {} has an empty bid program", l);
    if (L.action_type == ActionType::kProgram && L.action_program.instructions.empty())
      return fmt::format("learner {} has an empty action program", l);
  }
  for (TeamId t = 0; t < teams_.size(); ++t)
    if (team_alive_[t] && in[t] != teams_[t].in_refs)
      return fmt::format("team {} in_refs {} but {} learners point at it", t, teams_[t].in_refs, in[t]);
  std::size_t roots = 0;
  for (TeamId t = 0; t < teams_.size(); ++t) roots += is_root(t);
  if (roots != num_roots_) return fmt::format("root count {} but {} teams are roots", num_roots_, roots);
  // Acyclic: depth-first search with colours over team -> team edges.
  std::vector<std::uint8_t> colour(teams_.size(), 0);
  std::vector<std::pair<TeamId, std::size_t>> stack;
  for (TeamId s = 0; s < teams_.size(); ++s) {
    if (!team_alive_[s] || colour[s]) continue;
    stack.push_back({s, 0});
    colour[s] = 1;
    while (!stack.empty()) {
      auto& [t, i] = stack.back();
      if (i == teams_[t].learners.size()) {
        colour[t] = 2;
        stack.pop_back();
        continue;
      }
      const Learner& L = learners_[teams_[t].learners[i++]];
      if (L.action_type != ActionType::kTeam) continue;
      if (colour[L.team] == 1) return fmt::format("cycle through team {}", L.team);
      if (colour[L.team] == 0) {
        colour[L.team] = 1;
        stack.push_back({L.team, 0});
      }
    }
  }
  return "";
}

void reachable(const Graph& g, TeamId root, std::vector<TeamId>& teams, std::vector<LearnerId>& learners) {
  teams.clear();
  learners.clear();
  std::vector<TeamId> stack{root};
  std::vector<bool> seen_team(g.team_capacity(), false), seen_learner(g.learner_capacity(), false);
  seen_team[root] = true;
  while (!stack.empty()) {
    const TeamId t = stack.back();
    stack.pop_back();
    teams.push_back(t);
    const auto& ls = g.team(t).learners;
    for (auto it = ls.rbegin(); it != ls.rend(); ++it) {
      const LearnerId l = *it;
      const Learner& L = g.learner(l);
      if (L.action_type == ActionType::kTeam && !seen_team[L.team]) {
        seen_team[L.team] = true;
        stack.push_back(L.team);
      }
    }
    for (LearnerId l : ls)
      if (!seen_learner[l]) {
        seen_learner[l] = true;
        learners.push_back(l);
      }
  }
}

}  // namespace tpg
