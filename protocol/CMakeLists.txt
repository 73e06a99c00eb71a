# protocol/: the portable frame codec and messages (issue 4). Nothing is built here yet.
