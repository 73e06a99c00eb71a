# firmware/: the portable control core (issue 5). Nothing is built here yet.
