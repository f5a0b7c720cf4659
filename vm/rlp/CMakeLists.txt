# vm/rlp: see DESIGN.md
