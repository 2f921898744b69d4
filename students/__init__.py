"""Students of the teacher: the shared training framework (:mod:`students.train`) and the models
(:mod:`students.tcp`; ThinkTwice next), each a drop-in leaderboard agent."""
