# The command-line tool, tested by running the real binary (help, validate, run, report, resume
# after SIGKILL / SIGINT, bad input). Links tb_campaign to read the results back and to compute the
# expected resolved scenarios.
tb_add_test(test_cli SOURCES test_cli.cc DEPS tb_campaign LABELS apps)
target_compile_definitions(test_cli PRIVATE TB_TESTBED_EXE="$<TARGET_FILE:testbed>")
add_dependencies(test_cli testbed)
# Hostile input and interruptions (issue 12): counts, budgets, signals mid-trial, read-only commands,
# corrupt and damaged databases, resume after the last trial, messages that name file and field.
tb_add_test(test_cli_hardening SOURCES test_cli_hardening.cc DEPS tb_campaign LABELS apps)
target_compile_definitions(test_cli_hardening PRIVATE TB_TESTBED_EXE="$<TARGET_FILE:testbed>")
add_dependencies(test_cli_hardening testbed)
# The malformed-input corpus tests/data/bad/ and damaged databases (issue 12, item 8).
tb_add_test(test_bad_corpus SOURCES test_bad_corpus.cc DEPS tb_campaign LABELS apps)
target_compile_definitions(test_bad_corpus PRIVATE TB_TESTBED_EXE="$<TARGET_FILE:testbed>")
add_dependencies(test_bad_corpus testbed)
# Kill/resume soak (issue 12): SIGKILL at 12 seeded random moments, the report window included.
tb_add_test(test_kill_soak SOURCES test_kill_soak.cc DEPS tb_campaign LABELS apps)
target_compile_definitions(test_kill_soak PRIVATE TB_TESTBED_EXE="$<TARGET_FILE:testbed>")
add_dependencies(test_kill_soak testbed)
# Record and replay from the command line (docs/record_replay.md): exit codes and messages.
tb_add_test(test_cli_record_replay SOURCES test_cli_record_replay.cc DEPS tb_campaign LABELS apps)
target_compile_definitions(test_cli_record_replay PRIVATE TB_TESTBED_EXE="$<TARGET_FILE:testbed>")
add_dependencies(test_cli_record_replay testbed)
# The loopback robot from the command line (docs/robot_server.md): serve-robot and run --robot in two
# processes give the in-process tables; a robot killed mid-campaign is survived (about 40 s).
tb_add_test(test_cli_robot SOURCES test_cli_robot.cc DEPS tb_campaign LABELS apps)
target_compile_definitions(test_cli_robot PRIVATE TB_TESTBED_EXE="$<TARGET_FILE:testbed>")
add_dependencies(test_cli_robot testbed)
