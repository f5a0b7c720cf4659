# vm/fixed: see DESIGN.md
