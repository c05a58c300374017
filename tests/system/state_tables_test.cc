// docs/protocol.md's tables of transitions are generated from the code's own tables: the agent's
// AgentEndpoint::After, the plant's PlantEndpoint::MayFollow and the coordinator's
// RepetitionCoordinator::MayFollow, each asked for every pair. The test fails when the
// document's copy differs, so that the specification cannot drift from what runs. (That the
// names below are every enumerator of the code's enums is checked by
// tests/build/state_machines_are_documented.sh, which reads the headers.)
// DLC_PRINT_TABLES=1 prints the generated blocks, to paste into the document.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "axis_agent/agent_endpoint.h"
#include "coordinator/repetition_coordinator.h"
#include "plant_server/plant_endpoint.h"

namespace dlc {
namespace {

template <typename Enum>
using Names = std::vector<std::pair<Enum, std::string>>;

const Names<AgentEndpoint::Stage>& AgentStages() {
  using S = AgentEndpoint::Stage;
  static const Names<S> names = {{S::kAwaitingSession, "AWAITING_SESSION"},
                                 {S::kAwaitingStart, "AWAITING_START"},
                                 {S::kRunning, "RUNNING"},
                                 {S::kRefusing, "REFUSING"},
                                 {S::kStopped, "STOPPED"},
                                 {S::kFailed, "FAILED"}};
  return names;
}

const Names<AgentEndpoint::Event>& AgentEvents() {
  using E = AgentEndpoint::Event;
  static const Names<E> names = {{E::kCoordinatorHeard, "COORDINATOR_HEARD"},
                                 {E::kStartOfNext, "START_OF_NEXT"},
                                 {E::kStartOfOther, "START_OF_OTHER"},
                                 {E::kEnd, "END"},
                                 {E::kLearned, "LEARNED"},
                                 {E::kStop, "STOP"},
                                 {E::kRefusal, "REFUSAL"},
                                 {E::kFailure, "FAILURE"}};
  return names;
}

const Names<PlantEndpoint::Stage>& PlantStages() {
  using S = PlantEndpoint::Stage;
  static const Names<S> names = {{S::kIdle, "IDLE"},
                                 {S::kStepping, "STEPPING"},
                                 {S::kArming, "ARMING"},
                                 {S::kPlayingLive, "PLAYING_LIVE"},
                                 {S::kCollecting, "COLLECTING"},
                                 {S::kPlayingTables, "PLAYING_TABLES"},
                                 {S::kDelivering, "DELIVERING"},
                                 {S::kDone, "DONE"}};
  return names;
}

const Names<RepetitionCoordinator::Phase>& CoordinatorPhases() {
  using P = RepetitionCoordinator::Phase;
  static const Names<P> names = {{P::kStarting, "STARTING"}, {P::kRunning, "RUNNING"},
                                 {P::kEnding, "ENDING"},     {P::kStopping, "STOPPING"},
                                 {P::kFinished, "FINISHED"}, {P::kFailed, "FAILED"}};
  return names;
}

// Rows: stages; columns: events; a cell: the stage after the event ("·": it stays).
std::string AgentTable() {
  std::string text = "| agent stage \\ event |";
  for (const auto& [event, name] : AgentEvents()) text += " " + name + " |";
  text += "\n|---|";
  for (std::size_t i = 0; i < AgentEvents().size(); ++i) text += "---|";
  text += "\n";
  for (const auto& [stage, stage_name] : AgentStages()) {
    text += "| " + stage_name + " |";
    for (const auto& [event, event_name] : AgentEvents()) {
      const AgentEndpoint::Stage next = AgentEndpoint::After(stage, event);
      std::string cell = "·";
      for (const auto& [s, name] : AgentStages()) {
        if (s == next && next != stage) cell = name;
      }
      text += " " + cell + " |";
    }
    text += "\n";
  }
  return text;
}

// Rows: from; a cell: the stages it may go to, in the enum's order ("—": none).
template <typename Enum, typename Rule>
std::string FollowTable(const std::string& who, const Names<Enum>& names, Rule may_follow) {
  std::string text = "| " + who + " from | may go to |\n|---|---|\n";
  for (const auto& [from, from_name] : names) {
    std::string to_list;
    for (const auto& [to, to_name] : names) {
      if (may_follow(from, to)) to_list += (to_list.empty() ? "" : ", ") + to_name;
    }
    text += "| " + from_name + " | " + (to_list.empty() ? "—" : to_list) + " |\n";
  }
  return text;
}

std::string PlantTable() {
  return FollowTable("plant stage", PlantStages(), PlantEndpoint::MayFollow);
}

std::string CoordinatorTable() {
  return FollowTable("coordinator phase", CoordinatorPhases(), RepetitionCoordinator::MayFollow);
}

// The text of docs/protocol.md between "<!-- generated: NAME -->" and "<!-- end: NAME -->".
std::string Generated(const std::string& name) {
  std::ifstream in(DLC_SOURCE_DIR "/docs/protocol.md");
  std::stringstream whole;
  whole << in.rdbuf();
  const std::string text = whole.str();
  const std::string open = "<!-- generated: " + name + " -->\n", close = "<!-- end: " + name + " -->";
  const std::size_t from = text.find(open), to = text.find(close);
  if (from == std::string::npos || to == std::string::npos || to < from) return "(missing)";
  return text.substr(from + open.size(), to - from - open.size());
}

void ExpectDocumented(const std::string& name, const std::string& table) {
  if (std::getenv("DLC_PRINT_TABLES") != nullptr) {
    std::printf("<!-- generated: %s -->\n%s<!-- end: %s -->\n\n", name.c_str(), table.c_str(),
                name.c_str());
  }
  EXPECT_EQ(Generated(name), table)
      << "docs/protocol.md's table '" << name << "' is not the code's; DLC_PRINT_TABLES=1 prints it";
}

TEST(StateTablesTest, TheAgentsTransitionsAreTheDocumentsTable) {
  ExpectDocumented("agent transitions", AgentTable());
}

TEST(StateTablesTest, ThePlantsTransitionsAreTheDocumentsTable) {
  ExpectDocumented("plant transitions", PlantTable());
}

TEST(StateTablesTest, TheCoordinatorsTransitionsAreTheDocumentsTable) {
  ExpectDocumented("coordinator transitions", CoordinatorTable());
}

}  // namespace
}  // namespace dlc
