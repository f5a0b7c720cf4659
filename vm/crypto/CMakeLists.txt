# vm/crypto: see DESIGN.md
