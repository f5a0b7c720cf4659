# The protocol library robot controllers, nodes and the launcher link: frame codec, message structs, client
# authentication (signatures and MACs from vm/crypto) and a blocking POSIX-socket client. Kept free of the world
# and of Asio on purpose.
swarm_library(NAME simulator_protocol
    SOURCES codec.cpp auth.cpp client.cpp
    DEPS swarm::vm::base swarm::vm::crypto)
