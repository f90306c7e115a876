"""The fixed set of commands whose --json / CSV answers are frozen (issue 11, 12).

``record.py`` runs each case and stores what it printed and wrote in
``recorded.json``; ``test_golden.py`` runs them again and requires every
recorded JSON key to hold the same value and every recorded CSV column the
same text. New keys and columns may appear (contracts grow by addition);
nothing recorded may change or disappear.

Each case is (name, argv, files): ``files`` are outputs the command writes,
named relative to its working directory.
"""

from __future__ import annotations

BATCH_CSV = """command,vehicle,curve,gap,offset,clearance,kerb,speed,space_ahead,length,from,to,obstacle_length,obstacle_speed,max_moves
xmin,car,cubic,,,,,,,,,,,,
xmin,truck,quintic,,3.5,,,,,,,,,,
xmin,robot,cosine,,2.0,,,,,,,,,,
park,car,,6.2,,,,,,,,,,,
park,car,cosine,6.2,,0.0,0.3,,,,,,,,
park,truck,,16,,,,,,,,,,,
park,robot,,3.9,,,,0.5,,,,,,,
park,car,,5.2,,,,,,,,,,,1
moveoff,car,,,,,,,1.8,,,,,,
moveoff,truck,quintic,,,,,,3,,,,,,
lanechange,car,,,,,,25,,,,,,,
overtake,car,,,,,,25,,,,,4.5,20,
shift,car,,,1.5,,,,4,,,,,,
connect,car,,,,,,,,,"0,0,30,5","12,4,-10,-3",,,
"""

CASES: list[tuple[str, list[str], list[str]]] = [
    ("xmin_all_json", ["xmin", "--curve", "all", "--json"], []),
    ("xmin_truck_json", ["xmin", "--vehicle", "truck", "--curve", "all", "--json"], []),
    ("xmin_robot_offset", ["xmin", "--vehicle", "robot", "--curve", "quintic", "--offset", "1.7", "--max-steer", "35", "--json"], []),
    ("table_json", ["table", "--json"], []),
    ("table_json_c", ["table", "--clearance", "0.05", "--json"], []),
    ("table_csv", ["table", "--csv", "table.csv"], ["table.csv"]),
    ("park_json", ["park", "--gap", "6.2", "--json"], []),
    ("park_kerb_json", ["park", "--gap", "6.2", "--kerb", "0.3", "--json"], []),
    ("park_cosine_c0", ["park", "--gap", "5.5", "--curve", "cosine", "--clearance", "0", "--json"], []),
    ("park_truck_json", ["park", "--vehicle", "truck", "--gap", "16", "--json"], []),
    ("park_robot_json", ["park", "--vehicle", "robot", "--gap", "3.9", "--json"], []),
    ("park_robot_quintic", ["park", "--vehicle", "robot", "--gap", "3.9", "--curve", "quintic", "--json"], []),
    ("park_start", ["park", "--gap", "6.2", "--start", "1.0", "--json"], []),
    ("park_csv", ["park", "--gap", "6.2", "--csv", "park.csv", "--trajectory", "traj.csv"], ["park.csv", "traj.csv"]),
    ("moveoff_json", ["moveoff", "--space-ahead", "1.8", "--json"], []),
    ("moveoff_truck", ["moveoff", "--vehicle", "truck", "--space-ahead", "3", "--curve", "quintic", "--json"], []),
    ("lanechange_json", ["lanechange", "--speed", "25", "--json"], []),
    ("lanechange_csv", ["lanechange", "--speed", "10", "--csv", "lc.csv", "--trajectory", "lct.csv"], ["lc.csv", "lct.csv"]),
    ("overtake_json", ["overtake", "--obstacle-length", "4.5", "--speed", "25", "--obstacle-speed", "20", "--json"], []),
    ("shift_json", ["shift", "--offset", "1.5", "--space-ahead", "4", "--json"], []),
    ("connect_json", ["connect", "--from", "0,0,30,5", "--to", "12,4,-10,-3", "--json"], []),
    ("path_csv", ["path", "--curve", "quintic", "--length", "6.5"], []),
    ("vehicles_show", ["vehicles", "show", "truck", "--json"], []),
    ("batch_csv", ["batch", "jobs.csv", "--jobs", "1"], []),
    ("batch_jsonl", ["batch", "jobs.csv", "--jobs", "1", "-o", "out.jsonl"], ["out.jsonl"]),
]
