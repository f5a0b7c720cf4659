# chain/storage: LevelDB block, receipt, tx-lookup and head storage with geth-like keys, plus the flat
# persisted state of the head block. LevelDB Status becomes StorageError at this boundary.
swarm_library(NAME chain_storage
    SOURCES chain_store.cpp
    DEPS swarm::chain::block swarm::chain::state leveldb::leveldb)
