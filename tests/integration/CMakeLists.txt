# Integration tests: real processes talking LCM over udpm, each test inside its own private
# network namespace (scripts/in_netns), so nothing reaches the host's network. A test that
# cannot run here (not root and no user namespaces, no Xvfb, no JDK...) exits 77: ctest SKIP.
#
# To add one:
#   dlc_add_integration_test(NAME my_test COMMAND my_test.sh [ARGS...]
#                            [TIMEOUT seconds] [DEPENDS target...] [NO_NETNS])
# COMMAND is a script in this folder or a target built by dlc_add_integration_program.
# The test gets, in its environment:
#   DLC_SOURCE_DIR, DLC_BINARY_DIR, DLC_BIN (= ${DLC_BINARY_DIR}/bin),
#   DLC_JAR (the lcmtypes jar for lcm-spy; empty without a JDK),
#   DLC_TEST_OUT (a fresh-per-build folder ${DLC_BINARY_DIR}/integration/<name> for its files).
# DEPENDS lists the targets it runs; a script should check they exist and say which to build.
#   dlc_add_integration_program(NAME tool SOURCES a.cc...)  builds ${DLC_BIN}/tool linked to the
#   dlc libraries (DLC_TEST_LIBRARIES).
set(DLC_INTEGRATION_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(DLC_IN_NETNS ${CMAKE_SOURCE_DIR}/scripts/in_netns)
if(NOT DEFINED DLC_JAR)
  set(DLC_JAR "")
endif()

function(dlc_add_integration_program)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_include_directories(${ARG_NAME} PRIVATE ${DLC_TESTS_INCLUDE_ROOT})
  target_link_libraries(${ARG_NAME} PRIVATE ${DLC_TEST_LIBRARIES})
  target_compile_definitions(${ARG_NAME} PRIVATE
    DLC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" DLC_BINARY_DIR="${CMAKE_BINARY_DIR}")
endfunction()

function(dlc_add_integration_test)
  cmake_parse_arguments(ARG "NO_NETNS" "NAME;TIMEOUT" "COMMAND;DEPENDS" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_COMMAND)
    message(FATAL_ERROR "dlc_add_integration_test needs NAME and COMMAND")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  list(GET ARG_COMMAND 0 program)
  list(REMOVE_AT ARG_COMMAND 0)
  if(TARGET ${program})
    set(program $<TARGET_FILE:${program}>)
  elseif(EXISTS ${DLC_INTEGRATION_DIR}/${program})
    set(program ${DLC_INTEGRATION_DIR}/${program})
  endif()
  if(ARG_NO_NETNS)
    set(command ${program} ${ARG_COMMAND})
  else()
    set(command ${DLC_IN_NETNS} ${program} ${ARG_COMMAND})
  endif()
  add_test(NAME ${ARG_NAME} COMMAND ${command})
  set_tests_properties(${ARG_NAME} PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT ${ARG_TIMEOUT}
    LABELS integration
    ENVIRONMENT "DLC_SOURCE_DIR=${CMAKE_SOURCE_DIR};DLC_BINARY_DIR=${CMAKE_BINARY_DIR};DLC_BIN=${CMAKE_BINARY_DIR}/bin;DLC_JAR=${DLC_JAR};DLC_TEST_OUT=${CMAKE_BINARY_DIR}/integration/${ARG_NAME}")
  if(ARG_DEPENDS)
    # Make `cmake --build . --target dlc_integration` build everything the tests run.
    add_dependencies(dlc_integration ${ARG_DEPENDS})
  endif()
endfunction()

add_custom_target(dlc_integration)

# --- transport --------------------------------------------------------------------------------
dlc_add_integration_program(NAME lcm_probe SOURCES lcm_probe.cc)
dlc_add_integration_test(NAME lcm_spy_decodes_every_channel COMMAND lcm_spy_test.sh
                         TIMEOUT 180 DEPENDS lcm_probe)
dlc_add_integration_test(NAME dlc_spy_decodes_every_channel COMMAND lcm_spy_test.sh dlc
                         TIMEOUT 180 DEPENDS lcm_probe dlc)
if(TARGET dlc_lcmtypes_jar)
  add_dependencies(dlc_integration dlc_lcmtypes_jar)
endif()
dlc_add_integration_test(NAME lossy_link_drops_and_duplicates COMMAND lossy_link_test.sh
                         TIMEOUT 120 DEPENDS lcm_probe)
dlc_add_integration_test(NAME reordering_lockstep_matches_simulate
                         COMMAND reordering_lockstep_matches_simulate.sh
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)

# --- protocol (plant_server, axis_agent, coordinator): add yours below -------------------------
# Noise, a disturbance, a load and saturation over processes: simulate's bytes, lock-step and batch.
dlc_add_integration_test(NAME noise_matches_simulate COMMAND noise_matches_simulate.sh
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME lockstep_matches_simulate COMMAND lockstep_matches_simulate.sh
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME learning_laws_lockstep_match_simulate
                         COMMAND learning_laws_lockstep_match_simulate.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME identify_matches_simulate COMMAND identify_matches_simulate.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME q_filter_lockstep_matches_simulate
                         COMMAND q_filter_lockstep_matches_simulate.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME mujoco_modes_match_simulate COMMAND mujoco_modes_match_simulate.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME mujoco_keys_and_restarts_match_simulate
                         COMMAND mujoco_keys_and_restarts_match_simulate.sh
                         TIMEOUT 180 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_program(NAME forger SOURCES forger.cc)
dlc_add_integration_test(NAME forgeries_are_refused_with_keys COMMAND forgeries_are_refused.sh
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator forger)
dlc_add_integration_test(NAME old_log_does_not_hijack_a_run COMMAND old_log_does_not_hijack_a_run.sh
                         TIMEOUT 180 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME second_coordinator_is_named COMMAND second_coordinator_is_named.sh
                         TIMEOUT 180 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME second_coordinator_of_one_session_is_named
                         COMMAND second_coordinator_is_named.sh same-session
                         TIMEOUT 180 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME foreign_key_set_is_named COMMAND foreign_key_set_is_named.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)
# LD_PRELOAD shim: a process whose wall clock is set wrong (only the wall clock).
add_library(wall_clock_offset SHARED wall_clock_offset.c)
target_link_libraries(wall_clock_offset PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(wall_clock_offset PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
dlc_add_integration_test(NAME clock_skew_is_named COMMAND clock_skew_is_named.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator wall_clock_offset)
dlc_add_integration_program(NAME rogue_publisher SOURCES rogue_publisher.cc)
# Its empty reports let GCC 12 fold the encoded size to a constant and then warn about the
# (never taken) array loops of lcm_coretypes.h: a known false positive of -Warray-bounds.
target_compile_options(rogue_publisher PRIVATE -Wno-array-bounds)
dlc_add_integration_test(NAME rogue_does_not_change_results COMMAND rogue_does_not_change_results.sh
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator rogue_publisher)
dlc_add_integration_test(NAME agent_restart_resumes COMMAND agent_restart_resumes.sh
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
# protocol.mode batch equals dlc simulate under 5 % loss with an agent killed and restarted.
dlc_add_integration_test(NAME batch_survives_loss_and_agent_kills
                         COMMAND agent_restart_resumes.sh batch 0.05
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
# The plant server or the coordinator SIGKILLed twice mid-run and started again with the same
# arguments: simulate's errors.csv and history.csv (lock-step; batch on the clock).
dlc_add_integration_test(NAME plant_restart_resumes COMMAND process_restart_resumes.sh plant
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME plant_restart_resumes_batch
                         COMMAND process_restart_resumes.sh plant batch
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
# With noise, a disturbance, a load and saturation: the restarted plant draws the same numbers.
dlc_add_integration_test(NAME plant_restart_resumes_noisy
                         COMMAND process_restart_resumes.sh plant lockstep noisy
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME coordinator_restart_resumes
                         COMMAND process_restart_resumes.sh coordinator
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME coordinator_restart_resumes_batch
                         COMMAND process_restart_resumes.sh coordinator batch
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
# A journal or agent memory write refused mid-run (a full disk), then every process started
# again: simulate's results; the journal case is the window "agents ahead of the journal".
dlc_add_integration_test(NAME journal_write_failure_resumes
                         COMMAND write_failure_resumes.sh journal
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME journal_write_failure_resumes_batch
                         COMMAND write_failure_resumes.sh journal batch
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME memory_write_failure_resumes
                         COMMAND write_failure_resumes.sh memory
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
# A damaged newest memory slot: the restarted agent names it and the slot it resumed from.
dlc_add_integration_test(NAME damaged_memory_slot_is_named
                         COMMAND damaged_memory_slot_is_named.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME lossy_lockstep_matches_simulate
                         COMMAND lossy_lockstep_matches_simulate.sh
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)

# --- separate machines, emulated: four network namespaces on a bridge (they make their own) ---
dlc_add_integration_test(NAME emulated_hosts_match_simulate
                         COMMAND emulated_hosts_match_simulate.sh
                         TIMEOUT 300 NO_NETNS DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME latency_lockstep_matches_simulate
                         COMMAND latency_lockstep_matches_simulate.sh fault_plan
                         TIMEOUT 300 NO_NETNS DEPENDS dlc plant_server axis_agent coordinator)
# Kernel-level latency (tools/nfqueue_delay; SKIP when libnetfilter-queue-dev is missing).
set(dlc_nfqueue_delay_target "")
if(TARGET nfqueue_delay)
  set(dlc_nfqueue_delay_target nfqueue_delay)
endif()
dlc_add_integration_test(NAME nfqueue_latency_lockstep_matches_simulate
                         COMMAND latency_lockstep_matches_simulate.sh nfqueue
                         TIMEOUT 300 NO_NETNS
                         DEPENDS dlc plant_server axis_agent coordinator ${dlc_nfqueue_delay_target})
# scripts/latency_study at its smallest: its table's lock-step rows equal dlc simulate.
dlc_add_integration_test(NAME latency_study_matches_simulate
                         COMMAND latency_study_matches_simulate.sh
                         TIMEOUT 300 NO_NETNS
                         DEPENDS dlc plant_server axis_agent coordinator ${dlc_nfqueue_delay_target})

# scripts/noise_study at 150 repetitions: every variant's run, its table and the comparison plots
# (dlc simulate, analyze and plot only: no LCM).
dlc_add_integration_test(NAME noise_study_runs_every_variant
                         COMMAND noise_study_runs_every_variant.sh
                         TIMEOUT 120 NO_NETNS DEPENDS dlc)

# protocol.mode realtime over emulated hosts: no latency, no miss and simulate's result; 25 ms
# one-way (> T) in the kernel, misses counted and held inputs in history.csv.
dlc_add_integration_test(NAME realtime_holds_late_inputs COMMAND realtime_holds_late_inputs.sh
                         TIMEOUT 300 NO_NETNS
                         DEPENDS dlc plant_server axis_agent coordinator ${dlc_nfqueue_delay_target})

# A silent or vanished peer ends every process with an error naming the channel.
dlc_add_integration_test(NAME dead_peer_names_the_channel COMMAND dead_peer_names_the_channel.sh
                         TIMEOUT 120 DEPENDS plant_server axis_agent coordinator)

# Recording: dlc launch --lcm-log runs the real lcm-logger; the log equals the run's history.csv.
dlc_add_integration_program(NAME lcm_log_reader SOURCES lcm_log_reader.cc)
dlc_add_integration_test(NAME lcm_log_records_the_run COMMAND lcm_log_records_the_run.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator lcm_log_reader)

# dlc replay: the run's folder rebuilt from its LCM log, byte for byte, in every protocol mode;
# what the key set refuses in an edited log named and counted, a cut log partial, two sessions.
foreach(mode lockstep realtime batch)
  dlc_add_integration_test(NAME replay_rebuilds_the_${mode}_run
                           COMMAND replay_rebuilds_the_run.sh ${mode}
                           TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)
endforeach()
dlc_add_integration_test(NAME replay_names_what_it_refuses COMMAND replay_names_what_it_refuses.sh
                         TIMEOUT 180 DEPENDS dlc plant_server axis_agent coordinator)

# dlc split: each process's own file, and a run of another T refused by plant and agent.
dlc_add_integration_test(NAME split_files_are_enforced COMMAND split_files_are_enforced.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)

# A stranger's run (another T, its own session) heard first never stops an agent without
# --session, and a lonely agent fails in the one-line error form (docs/protocol.md §4.2, §10).
dlc_add_integration_test(NAME strangers_run_never_stops_an_agent
                         COMMAND strangers_run_never_stops_an_agent.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)

# The conformance suite of docs/protocol.md §14, for the project's own three programs: each run
# as the process under test against the project's others.
foreach(conformance_role plant agent coordinator)
  if(conformance_role STREQUAL plant)
    set(conformance_program plant_server)
  elseif(conformance_role STREQUAL agent)
    set(conformance_program axis_agent)
  else()
    set(conformance_program coordinator)
  endif()
  dlc_add_integration_test(NAME conformance_${conformance_role}
    COMMAND ${CMAKE_SOURCE_DIR}/scripts/conformance --bin ${CMAKE_BINARY_DIR}/bin
            --out ${CMAKE_BINARY_DIR}/integration/conformance_${conformance_role}
            ${conformance_role} ${CMAKE_BINARY_DIR}/bin/${conformance_program}
    TIMEOUT 180 DEPENDS dlc plant_server axis_agent coordinator rogue_publisher)
endforeach()

# A process that refuses the run (another run's --memory, another split) ends every other one
# at once, each naming the one that refused, not after its peer timeout.
dlc_add_integration_test(NAME refusal_ends_every_process COMMAND refusal_ends_every_process.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)
# A fresh run given another run's --memory (batch, 2 repetitions learned: START(1) = n - 2) is
# refused naming both sessions, and nothing in the folder changes.
dlc_add_integration_test(NAME another_sessions_memory_is_refused
                         COMMAND another_sessions_memory_is_refused.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)
# An agent refusing another session's memory as it starts (given --session) is heard by a
# coordinator started after it: every process ends at once naming it, not at its peer timeout.
dlc_add_integration_test(NAME startup_refusal_reaches_a_later_coordinator
                         COMMAND startup_refusal_reaches_a_later_coordinator.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)
# A plant whose simulation goes unstable ends every process at once, keeping the repetitions done.
dlc_add_integration_test(NAME unstable_plant_ends_every_process
                         COMMAND unstable_plant_ends_every_process.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)

# Ctrl-C keeps the repetitions done, equal to dlc simulate's, and says they are partial.
# Runaway learning: a report that is not finite stops the distributed run at once, naming it.
dlc_add_integration_test(NAME runaway_learning_stops_and_says_why
                         COMMAND runaway_learning_stops_and_says_why.sh
                         TIMEOUT 180 DEPENDS dlc plant_server axis_agent coordinator)

dlc_add_integration_test(NAME interrupted_run_keeps_partial_results
                         COMMAND interrupted_run_keeps_partial_results.sh
                         TIMEOUT 180 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME folders_are_claimed COMMAND folders_are_claimed.sh
                         TIMEOUT 180 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME launch_resumes_after_sigint COMMAND launch_resumes.sh INT
                         TIMEOUT 180 DEPENDS dlc plant_server axis_agent coordinator)
dlc_add_integration_test(NAME launch_resumes_after_sigkill COMMAND launch_resumes.sh KILL
                         TIMEOUT 180 DEPENDS dlc plant_server axis_agent coordinator)

# Many axes: a 16-axis chain from `dlc scenario chain` over udpm and an 8-axis one over mpudpm,
# N agents each, equal to dlc simulate.
dlc_add_integration_test(NAME many_axes_lockstep_matches_simulate
                         COMMAND many_axes_lockstep_matches_simulate.sh
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
# scripts/syscall_count under strace -f of a real lock-step run: about two sendmsg a sample for
# the plant, one for each agent, and bytes that add up (SKIP without strace).
dlc_add_integration_test(NAME syscall_count_counts_each_message
                         COMMAND syscall_count_counts_each_message.sh
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
# scripts/batch_timeline reads a real batch run's LCM log: every repetition whole, each step
# within it.
dlc_add_integration_test(NAME batch_timeline_reads_a_launch_log
                         COMMAND batch_timeline_reads_a_launch_log.sh
                         TIMEOUT 120 DEPENDS dlc plant_server axis_agent coordinator)
# tcpq:// through LCM's Java relay, equal to dlc simulate; a stopped relay is named (SKIP
# without java).
dlc_add_integration_test(NAME tcpq_lockstep_matches_simulate
                         COMMAND tcpq_lockstep_matches_simulate.sh
                         TIMEOUT 300 DEPENDS dlc plant_server axis_agent coordinator)
# dlc watch on real keyed runs: its lines equal errors.csv, it sends nothing but LCM's self
# test (strace), and under tmux its screen shows both axes and what its key file cannot check.
dlc_add_integration_test(NAME watch_shows_a_running_session
                         COMMAND watch_shows_a_running_session.sh
                         TIMEOUT 120 DEPENDS dlc dlc_watch plant_server axis_agent coordinator)
