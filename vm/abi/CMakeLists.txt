# vm/abi: the Solidity ABI codec (types, values, strict encoding/decoding, selectors, event topics, revert
# data). Pure and -fno-exceptions; the JSON ABI reader/writer is the separate vm/abi/json library.
swarm_library(NAME vm_abi
    SOURCES abi_type.cpp codec.cpp signature.cpp event.cpp revert.cpp
    DEPS swarm::vm::base swarm::vm::crypto)
add_subdirectory(json)
