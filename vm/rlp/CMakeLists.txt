# vm/rlp: strict RLP encoding and zero-copy decoding (Yellow Paper appendix B).
swarm_library(NAME vm_rlp
    SOURCES rlp.cpp
    DEPS swarm::vm::base)
