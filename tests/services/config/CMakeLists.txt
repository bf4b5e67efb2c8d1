tauguard_add_test(test_config_reader SOURCES test_config_reader.cpp LIBS tauguard::config)
# The command-line helpers of every subcommand (services/common/cli_args.hpp).
tauguard_add_test(test_cli_args SOURCES test_cli_args.cpp LIBS tauguard::common)
