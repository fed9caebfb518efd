from aohm.cli import main

raise SystemExit(main())
