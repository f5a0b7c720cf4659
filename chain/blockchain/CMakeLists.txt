# chain/blockchain: the chain of one node: import (Clique check, execution, root checks, atomic store, EIP-3436
# fork choice and reorg), block building, head and lookups, new-head events. Thread-safe behind one mutex.
swarm_library(NAME chain_blockchain
    SOURCES blockchain.cpp
    DEPS swarm::chain::consensus swarm::chain::storage swarm::chain::block swarm::chain::natives Threads::Threads)
