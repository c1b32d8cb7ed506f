"""The agents-side-by-side block of docs/results.md: written between its markers, with its
heading and intro, replacing the block already there and nothing else."""

from rlanimate.agent_comparison import BEGIN, END, HEADING, table, with_table


def test_the_block_carries_its_heading_and_intro_and_replaces_only_itself():
    block = table([], "Three agents, the same clips.")
    assert block.startswith(BEGIN) and block.endswith(END)
    assert HEADING in block and "Three agents, the same clips." in block
    page = f"# Results\n\nabove\n\n{table([], 'old intro')}\n\nbelow\n"
    updated = with_table(page, block)
    assert "old intro" not in updated and "Three agents, the same clips." in updated
    assert updated.startswith("# Results\n\nabove\n\n") and updated.endswith("\n\nbelow\n")
    # A page without the markers gets the block at its end.
    assert with_table("# Results\n", block) == "# Results\n\n" + block + "\n"
