swarm_test(NAME chain_trie_test SOURCES trie_test.cpp DEPS swarm::chain::trie nlohmann_json::nlohmann_json)
