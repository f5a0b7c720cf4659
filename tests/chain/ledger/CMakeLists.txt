# The ledger's audits (verify, replay, diff, stats), sources, CLI and views on chains built in-process: no
# ports, no processes, a few seconds.
swarm_test(NAME chain_ledger_test
    SOURCES ledger_test.cpp
    DEPS swarm::chain::ledger leveldb::leveldb
    TIMEOUT 120)
# Replay speed over a 10,000-block chain built in-process (blocks/s and tx/s); not run by CTest.
swarm_benchmark(NAME chain_ledger_replay_bench PLAIN
    SOURCES replay_bench.cpp
    DEPS swarm::chain::ledger)
