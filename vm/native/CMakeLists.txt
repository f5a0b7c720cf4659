# vm/native: see DESIGN.md
