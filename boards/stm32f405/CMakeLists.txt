# placeholder until the board lands
