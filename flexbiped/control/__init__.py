"""Everything that would run on the real robot. Never imports flexbiped.sim."""
