"""The ThinkTwice student (SPEC §9): encoder, decoder, loss, data, control and the ``thinktwice`` agent."""
